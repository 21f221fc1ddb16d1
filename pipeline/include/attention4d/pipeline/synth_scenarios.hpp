// The worlds `a4d synth` records: where the wearer's head, the AprilTag board and the person are
// at any time. The paper's Table I experiments (Oishi et al. 2021, §V-A), built with known truth:
//   static-walk          the board fixed in the map, the wearer walking around it at 1.0–2.5 m
//   dynamic-still-D      the board carried about, the wearer standing D m from it (D = 1.0 … 2.5)
//   dynamic-follow       the wearer following the carried board at ~1.5 m round the room
// where the wearer fixates points on the board, as the paper's subjects did; and
//   walk                 round the table, looking at whatever is in view
//   demo                 the walk, the board on a wall and a person walking about (--person)
//   tracking-loss        the walk with the lens covered for a second (black frames, 2.5–3.5 s) and
//                        a look over the shoulder (4.5–5.5 s: 100° and back, 200°/s on average) —
//                        for the tracker's loss and recovery; 6.5 s or more
//   field                the follow with two quick looks away (60° and back in 1 s from 4 s, 50°
//                        in 0.8 s from 7 s: up to ~200°/s) and a person about; with --photos
//                        and --person, what `a4d bench process` calls the field case; 8 s or more
//   two-wearers          two recordings in one world (two_wearer_scenarios()): A walks up to B,
//                        they look at each other, then B turns to the poster and A follows; 13 s
//                        or more
// Every head path starts still for a second (the IMU filter's start) and fades into motion with
// a quintic ramp: it must be smooth to its second derivative, since the IMU is that derivative.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "attention4d/core/camera.hpp"

namespace a4d {

enum class SynthBoard { none, in_map, carried };

// What the eyes look at over a stretch [from, to) of the recording (a scenario's gaze plan):
// whatever is in view, the other wearer's face, or the poster on the north wall.
enum class GazeTarget { in_view, other_face, poster };
struct GazeIntent {
    double from = 0, to = 0;
    GazeTarget target = GazeTarget::in_view;
};

struct SynthScenario {
    std::string name;
    std::function<Pose(double)> head;        // camera → world at a time (y up, floor at y = 0)
    SynthBoard board = SynthBoard::none;
    std::function<Pose(double)> board_pose;  // board → world (in_map: constant); its print faces -z
    bool gaze_on_board = false;              // fixations on points of the board; else on what is in view
    bool person = false;                     // its story has a person (the model from --person) walking about
    std::function<Pose(double)> person_root; // where a person walks (any scenario, with --person): model frame → world
    // Stretches [from, to) of the video that are black — a hand over the lens; the head, the IMU
    // and the gaze go on — and of a fast head turn (for synth.json; the head path has it).
    std::vector<std::pair<double, double>> dark, fast_turns;
    // Another wearer in the world (two-wearers): their scene camera → world, on this recording's
    // clock, and their name; they appear as the bundled figure (objects/wearer_body.hpp).
    std::function<Pose(double)> other_head;
    std::string other_name;
    std::vector<GazeIntent> gaze_plan;  // where it says nothing: whatever is in view (or the board)
    std::vector<std::pair<double, std::string>> events;  // Tobii API events: time, tag
};

// The two-wearers scenario: each wearer's recording as its own scenario on its own clock. B's
// recording starts `b_start_s` after A's (the joint clock is A's); both mark the event "sync" at
// the same instant.
struct TwoWearerScenarios {
    SynthScenario a, b;
    double b_start_s = 0;
};
TwoWearerScenarios two_wearer_scenarios();

// Throws a4d::Error listing the known names. "two-wearers": wearer A's recording.
SynthScenario synth_scenario(const std::string& name);
const std::vector<std::string>& synth_scenario_names();

}  // namespace a4d
