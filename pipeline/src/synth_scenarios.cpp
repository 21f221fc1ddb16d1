#include "attention4d/pipeline/synth_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

using std::numbers::pi;

const Eigen::Vector3d kDown(0, -1, 0);

// Still until 1 s, then a quintic fade to full motion over 1.5 s: `ramp` is the share of full
// motion (C2: its first two derivatives vanish at both ends), `travelled` its integral — the
// seconds of full-speed motion done by then.
struct MotionFade {
    double ramp = 0, travelled = 0, moving_for = 0;
    explicit MotionFade(double t) {
        const double fade = 1.5;
        moving_for = std::max(0.0, t - 1.0);
        const double u = std::min(1.0, moving_for / fade);
        ramp = u * u * u * (10 - 15 * u + 6 * u * u);
        travelled = moving_for < fade ? fade * u * u * u * u * (2.5 - 3 * u + u * u) : fade * 0.5 + (moving_for - fade);
    }
};

// A board held up facing `viewer`, turned by yaw and pitch wobbles (radians) as a hand holds it.
// The print (the board's -z side) faces the viewer; its rows run down.
Pose board_facing(const Eigen::Vector3d& centre, const Eigen::Vector3d& viewer, double yaw, double pitch) {
    Eigen::Vector3d away = centre - viewer;
    away.y() = 0;  // held upright
    const Pose upright = look_at(centre, centre + away.normalized(), kDown);
    Pose turned = upright;
    turned.linear() = upright.linear() * (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
                                             .toRotationMatrix();
    return turned;
}

// The demo room's walk round the table (the end-to-end tests' and `a4d bench process`'s path).
Pose walk_head(double t) {
    const MotionFade m(t);
    const double phase = 2 * pi / 24.0 * m.travelled;
    const Eigen::Vector3d eye(2.0 + 1.2 * std::sin(phase), 1.6 + m.ramp * 0.015 * std::sin(2 * pi * 1.8 * m.moving_for), 3.0 - 2.0 * std::cos(phase));
    const double s = m.moving_for;
    const Eigen::Vector3d target =
        Eigen::Vector3d(1.9, 0.9, 3.0) + m.ramp * Eigen::Vector3d(0.5 * std::sin(0.7 * s), 0.2 * std::sin(0.45 * s), 0.6 * std::sin(0.5 * s));
    return look_at(eye, target, kDown);
}

// A look over the shoulder from `start`: the head turns `amplitude` radians about the vertical
// through the camera and back in `duration` seconds (the turn sin² of the time: its rate is
// smooth, zero at both ends, π·amplitude/duration at its peak).
std::function<Pose(double)> with_shoulder_check(std::function<Pose(double)> head, double start, double duration, double amplitude) {
    return [head = std::move(head), start, duration, amplitude](double t) {
        Pose pose = head(t);
        const double u = (t - start) / duration;
        if (u <= 0 || u >= 1) return pose;
        const double s = std::sin(pi * u);
        pose.linear() = Eigen::AngleAxisd(amplitude * s * s, Eigen::Vector3d::UnitY()).toRotationMatrix() * pose.linear();
        return pose;
    };
}

// The board on its stand in the free north half of the room, facing south.
const Eigen::Vector3d kStandCentre(2.0, 1.3, 5.0);
Pose board_on_stand(double) { return board_facing(kStandCentre, kStandCentre - Eigen::Vector3d::UnitZ(), 0, 0); }

// Walking around the stand: the distance swings 2.5 → 1.0 → 2.5 m (period 14 s of full motion),
// the bearing ±34° (10 s); the head keeps the board near the middle of the view.
Pose static_walk_head(double t) {
    const MotionFade m(t);
    const double distance = 1.75 + 0.75 * std::cos(2 * pi * m.travelled / 14.0);
    const double bearing = 0.6 * std::sin(2 * pi * m.travelled / 10.0);
    const double s = m.moving_for;
    const Eigen::Vector3d eye = kStandCentre + Eigen::Vector3d(distance * std::sin(bearing), 0.3 + m.ramp * 0.015 * std::sin(2 * pi * 1.8 * s),
                                                               -distance * std::cos(bearing));
    const Eigen::Vector3d aim = kStandCentre + m.ramp * Eigen::Vector3d(0.08 * std::sin(0.9 * s), 0.05 * std::sin(0.6 * s), 0);
    return look_at(eye, aim, kDown);
}

// A person walking to and fro along the west wall (a thin ellipse of 0.1 × 1.8 m round
// (0.42, 2.4), at up to 0.7 m/s), facing where they go: beyond the table from the east side of
// the walk, and never in the walk's way (it keeps 0.4 m west of it).
Pose person_walking(double t) {
    const double rate = 0.7 / 1.8;  // rad/s
    const double angle = rate * t;
    Pose root = Pose::Identity();
    root.translation() = Eigen::Vector3d(0.42 + 0.1 * std::cos(angle), 0, 2.4 + 1.8 * std::sin(angle));
    const Eigen::Vector3d heading(-0.1 * std::sin(angle), 0, 1.8 * std::cos(angle));  // d/dt of the position, over the rate
    root.linear() = Eigen::AngleAxisd(std::atan2(heading.x(), heading.z()), Eigen::Vector3d::UnitY()).toRotationMatrix();
    return root;
}

// The demo's board, on the east wall by the shelf (the walk passes the stand's place).
Pose board_on_east_wall(double) {
    const Eigen::Vector3d centre(3.98, 1.45, 3.0);
    return board_facing(centre, centre - Eigen::Vector3d::UnitX(), 0, 0);
}

// The carried board's path in front of a standing wearer: ±0.4 m across (6 s), ±8 cm up and down
// (4 s), ±10 cm nearer and further (8 s); it turns ±20° and tips ±10° as a hand holds it.
Eigen::Vector3d carried_centre(double t) {
    return kStandCentre + Eigen::Vector3d(0.4 * std::sin(2 * pi * t / 6.0), 0.08 * std::sin(2 * pi * t / 4.0), 0.1 * std::sin(2 * pi * t / 8.0));
}

SynthScenario dynamic_still(double distance) {
    SynthScenario s;
    char name[32];
    std::snprintf(name, sizeof name, "dynamic-still-%.1f", distance);
    s.name = name;
    const Eigen::Vector3d stand = kStandCentre + Eigen::Vector3d(0, 0.3, -distance);
    // Standing: the body sways by a centimetre; the head follows the board two thirds of the way
    // (the eyes do the rest).
    s.head = [stand](double t) {
        const MotionFade m(t);
        const double u = m.moving_for;
        const Eigen::Vector3d eye =
            stand + m.ramp * Eigen::Vector3d(0.01 * std::sin(2 * pi * 0.23 * u), 0.005 * std::sin(2 * pi * 0.31 * u), 0.01 * std::sin(2 * pi * 0.17 * u));
        const Eigen::Vector3d aim = kStandCentre + m.ramp * (2.0 / 3.0) * (carried_centre(t) - kStandCentre);
        return look_at(eye, aim, kDown);
    };
    s.board = SynthBoard::carried;
    s.board_pose = [stand](double t) {
        return board_facing(carried_centre(t), stand, 0.35 * std::sin(2 * pi * t / 5.0), 0.17 * std::sin(2 * pi * t / 7.0));
    };
    s.gaze_on_board = true;
    return s;
}

// Round the table anticlockwise (seen from above) on an ellipse of 1.2 × 1.9 m: the board is
// carried a radian ahead (~1.5 m), the wearer follows at 0.5 m/s looking at it.
Eigen::Vector3d on_loop(double angle, double height) { return {2.0 - 1.2 * std::cos(angle), height, 3.0 + 1.9 * std::sin(angle)}; }
constexpr double kFollowRate = 0.32;  // rad/s of full motion: ~0.5 m/s along the loop
constexpr double kBoardAhead = 1.0;   // rad

Pose follow_head(double t) {
    const MotionFade m(t);
    const double angle = kFollowRate * m.travelled;
    const Eigen::Vector3d eye = on_loop(angle, 1.6 + m.ramp * 0.015 * std::sin(2 * pi * 1.8 * m.moving_for));
    return look_at(eye, on_loop(angle + kBoardAhead, 1.3), kDown);
}

Pose followed_board(double t) {
    const MotionFade m(t);
    const double angle = kFollowRate * m.travelled;
    const Eigen::Vector3d centre = on_loop(angle + kBoardAhead, 1.3 + 0.05 * std::sin(2 * pi * t / 3.0));
    return board_facing(centre, on_loop(angle, 1.6), 0.26 * std::sin(2 * pi * t / 5.0), 0.1 * std::sin(2 * pi * t / 7.0));
}

// Two wearers on one clock (the world's; A's recording starts at 0). Heads are given as a heading
// (yaw about +y from +z, pitch up) towards aims that change: each change a quintic blend of the
// two headings (C2, as the IMU needs), the short way round.
struct Heading {
    double yaw = 0, pitch = 0;
};
Heading heading_to(const Eigen::Vector3d& eye, const Eigen::Vector3d& aim) {
    const Eigen::Vector3d d = (aim - eye).normalized();
    return {std::atan2(d.x(), d.z()), std::asin(std::clamp(d.y(), -1.0, 1.0))};
}
double smooth_step(double from, double to, double t) {
    const double u = std::clamp((t - from) / (to - from), 0.0, 1.0);
    return u * u * u * (10 - 15 * u + 6 * u * u);
}
Heading blended(const Heading& a, const Heading& b, double share) {
    double dyaw = std::remainder(b.yaw - a.yaw, 2 * pi);
    return {a.yaw + share * dyaw, a.pitch + share * (b.pitch - a.pitch)};
}
Pose looking(const Eigen::Vector3d& eye, const Heading& h) {
    const Eigen::Vector3d d(std::sin(h.yaw) * std::cos(h.pitch), std::sin(h.pitch), std::cos(h.yaw) * std::cos(h.pitch));
    return look_at(eye, eye + d, kDown);
}
// Aims, each from its time on, blended in over `blend` seconds.
struct Aim {
    double from, blend;
    std::function<Eigen::Vector3d(double)> at;
};
Pose aiming(const Eigen::Vector3d& eye, const std::vector<Aim>& aims, double t) {
    Heading h = heading_to(eye, aims.front().at(t));
    for (std::size_t k = 1; k < aims.size(); ++k) h = blended(h, heading_to(eye, aims[k].at(t)), smooth_step(aims[k].from, aims[k].from + aims[k].blend, t));
    return looking(eye, h);
}

const Eigen::Vector3d kPosterCentre(1.9, 1.4, 5.99);
const Eigen::Vector3d kTableCentre(2.0, 0.8, 2.9);
constexpr double kBStart = 0.36;  // B pressed record this long after A
constexpr double kSyncAt = 0.8;   // the instant both mark "sync" (A's clock)

// A walks north along the west side of the table, 2.6 m in 4 s from 1 s, looking ahead; turns to
// B's face from 4.6 s; to the poster from 9.0 s; to the table from 12.6 s.
Eigen::Vector3d a_eye(double t) { return {0.9, 1.6, 1.0 + 2.6 * smooth_step(1.0, 5.0, t)}; }
// B stands north of the table swaying by millimetres; looks at the table, A's face from 5.0 s, the
// poster behind them from 8.0 s (a 140° turn over 1.6 s), the table again from 12.2 s.
Eigen::Vector3d b_eye(double t) {
    const MotionFade m(t - 0.5);
    return Eigen::Vector3d(2.0, 1.62, 4.7) + m.ramp * Eigen::Vector3d(0.005 * std::sin(2 * pi * 0.23 * t), 0.003 * std::sin(2 * pi * 0.31 * t), 0);
}
Pose a_head(double t) {
    static const std::vector<Aim> aims = {
        {0, 0, [](double u) { return Eigen::Vector3d(a_eye(u) + Eigen::Vector3d(0.5 * smooth_step(1.0, 3.0, u), -0.2, 2.5)); }},
        {4.6, 0.8, b_eye},
        {9.0, 1.0, [](double) { return kPosterCentre; }},
        {12.6, 0.8, [](double) { return kTableCentre; }}};
    return aiming(a_eye(t), aims, t);
}
Pose b_head(double t) {
    static const std::vector<Aim> aims = {
        {0, 0, [](double u) { return Eigen::Vector3d(1.6 + MotionFade(u - 0.5).ramp * 0.3 * std::sin(0.4 * u), 1.0, 2.5); }},
        {5.0, 0.6, a_eye},
        {8.0, 1.6, [](double) { return kPosterCentre; }},
        {12.2, 0.8, [](double) { return kTableCentre; }}};
    return aiming(b_eye(t), aims, t);
}

// One wearer's recording: the world clock shifted to theirs.
SynthScenario wearer_scenario(const std::string& other, std::function<Pose(double)> own, std::function<Pose(double)> others, double start,
                              std::vector<GazeIntent> plan) {
    SynthScenario s;
    s.name = "two-wearers";
    s.head = [own, start](double t) { return own(t + start); };
    s.other_head = [others, start](double t) { return others(t + start); };
    s.other_name = other;
    for (GazeIntent& intent : plan) intent.from -= start, intent.to -= start;
    s.gaze_plan = std::move(plan);
    s.events = {{kSyncAt - start, "sync"}};
    return s;
}

}  // namespace

TwoWearerScenarios two_wearer_scenarios() {
    TwoWearerScenarios w;
    w.b_start_s = kBStart;
    // The eyes: A on B's face 5.2–8.6 s, on the poster from 9.6 s (0.6 s after B); B on A's face
    // 5.6–8.0 s, on the poster 9.0–12.0 s.
    w.a = wearer_scenario("B", a_head, b_head, 0.0,
                          {{5.2, 8.6, GazeTarget::other_face}, {9.6, 12.4, GazeTarget::poster}});
    w.b = wearer_scenario("A", b_head, a_head, kBStart,
                          {{5.6, 8.0, GazeTarget::other_face}, {9.0, 12.0, GazeTarget::poster}});
    return w;
}

const std::vector<std::string>& synth_scenario_names() {
    static const std::vector<std::string> names{"static-walk", "dynamic-still-1.0", "dynamic-still-1.5", "dynamic-still-2.0", "dynamic-still-2.5",
                                                "dynamic-follow", "walk", "demo", "tracking-loss", "field", "two-wearers"};
    return names;
}

SynthScenario synth_scenario(const std::string& name) {
    if (name == "two-wearers") return two_wearer_scenarios().a;
    for (double distance : {1.0, 1.5, 2.0, 2.5}) {
        SynthScenario s = dynamic_still(distance);
        s.person_root = person_walking;
        if (s.name == name) return s;
    }
    SynthScenario s;
    s.name = name;
    if (name == "static-walk") {
        s.head = static_walk_head;
        s.board = SynthBoard::in_map;
        s.board_pose = board_on_stand;
        s.gaze_on_board = true;
    } else if (name == "dynamic-follow") {
        s.head = follow_head;
        s.board = SynthBoard::carried;
        s.board_pose = followed_board;
        s.gaze_on_board = true;
    } else if (name == "field") {
        // The follow with two quick looks away — 60° out and back in 1 s from 4 s (peak 188°/s),
        // 50° the other way in 0.8 s from 7 s (peak 196°/s) — and a person about: with --photos and
        // --person, `a4d bench process`'s field case.
        s.head = follow_head;
        struct Look {
            double start, duration, degrees;
        };
        for (const Look look : {Look{4.0, 1.0, 60.0}, Look{7.0, 0.8, -50.0}}) {
            s.head = with_shoulder_check(s.head, look.start, look.duration, look.degrees * pi / 180.0);
            s.fast_turns.emplace_back(look.start, look.start + look.duration);
        }
        s.board = SynthBoard::carried;
        s.board_pose = followed_board;
        s.gaze_on_board = true;
        s.person = true;
    } else if (name == "walk" || name == "demo") {
        s.head = walk_head;
        if (name == "demo") {
            s.board = SynthBoard::in_map;
            s.board_pose = board_on_east_wall;
            s.person = true;
        }
    } else if (name == "tracking-loss") {
        // Once the walk is at full speed (2.5 s): a second of dark, a second of walking, and the
        // turn — 100° out and back in a second: 200°/s on average, 314°/s at the peak.
        s.head = with_shoulder_check(walk_head, 4.5, 1.0, 100.0 * pi / 180.0);
        s.dark = {{2.5, 3.5}};
        s.fast_turns = {{4.5, 5.5}};
    } else {
        std::string known;
        for (const std::string& n : synth_scenario_names()) known += (known.empty() ? "" : ", ") + n;
        throw Error("a4d synth: unknown scenario '" + name + "' (known: " + known + ")");
    }
    s.person_root = person_walking;
    return s;
}

}  // namespace a4d
