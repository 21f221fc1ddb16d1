// The ground-truth tools: a4d synth and a4d eval.
#include <string>

#include <pybind11/stl.h>

#include "attention4d/pipeline/synth_evaluation.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"
#include "bindings.hpp"
#include "json_conversion.hpp"

namespace py = pybind11;

namespace a4d::python {

void bind_truth(py::module_& m) {
    m.def(
        "synth",
        [](const std::string& out, const std::string& scenario, double duration_s, std::uint32_t width, std::uint32_t height, std::uint32_t seed,
           double fps, double gaze_hz, double imu_hz, double gaze_noise_deg, double gaze_bias_deg, double motion_blur_ms, const std::string& person,
           const std::string& codec, int b_frames, bool map_gap) {
            SynthOptions o;
            o.out = out;
            o.scenario = scenario;
            o.duration_s = duration_s;
            o.width = width;
            o.height = height;
            o.seed = seed;
            o.fps = fps;
            o.gaze_hz = gaze_hz;
            o.imu_hz = imu_hz;
            o.gaze_noise_deg = gaze_noise_deg;
            o.gaze_bias_deg = gaze_bias_deg;
            o.motion_blur_ms = motion_blur_ms;
            o.person_model = person;
            o.codec = video_codec(codec);
            o.b_frames = b_frames;
            o.map_gap = map_gap;
            o.quiet = true;
            SynthSummary made;
            {
                py::gil_scoped_release unlocked;
                made = write_synthetic_recording(o);
            }
            py::dict summary;
            summary["frames"] = made.frames;
            summary["gaze_samples"] = made.gaze_samples;
            summary["valid_gaze_samples"] = made.valid_gaze_samples;
            summary["imu_samples"] = made.imu_samples;
            summary["initial_pose"] = made.initial_pose;
            return summary;
        },
        py::arg("out"), py::arg("scenario"), py::arg("duration_s"), py::arg("width"), py::arg("height"), py::arg("seed"), py::arg("fps"),
        py::arg("gaze_hz"), py::arg("imu_hz"), py::arg("gaze_noise_deg"), py::arg("gaze_bias_deg"), py::arg("motion_blur_ms"), py::arg("person"),
        py::arg("codec"), py::arg("b_frames"), py::arg("map_gap"));
    m.def(
        "evaluate",
        [](const std::string& result, const std::string& truth) {
            SynthEvaluation evaluation;
            {
                py::gil_scoped_release unlocked;
                evaluation = evaluate_synthetic_result(result, truth);
            }
            return to_python(to_json(evaluation));
        },
        py::arg("result"), py::arg("truth"));
}

}  // namespace a4d::python
