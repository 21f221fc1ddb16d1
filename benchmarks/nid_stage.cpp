#include "nid_stage.hpp"

#include <chrono>
#include <memory>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_gpu.hpp"
#include "attention4d/localization/nid_native.hpp"
#include "attention4d/localization/nid_tracker.hpp"

namespace a4d::bench {

std::vector<BenchRecord> run_nid_stage(Context& context, const BenchOptions& options) {
    OffscreenRenderer renderer(context);
    DrawInstance room;
    room.model = renderer.add_model(std::make_shared<SceneData>(make_demo_room()));
    std::vector<BenchRecord> records;
    // The Vulkan kernel the device would run: the chunk kernel on a CPU driver, atomics on a GPU.
    const NidKernel shader_kernel =
        context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? NidKernel::private_chunks : NidKernel::shared_atomics;
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> sizes =
        options.quick ? std::vector<std::pair<std::uint32_t, std::uint32_t>>{{160, 120}}
                      : std::vector<std::pair<std::uint32_t, std::uint32_t>>{{160, 120}, {320, 240}, {640, 480}};
    for (const auto& [w, h] : sizes) {
        RenderView view;
        const double f = 0.78 * w;
        view.intrinsics = {f, f, (w - 1) / 2.0, (h - 1) / 2.0, 0, w, h};
        view.world_from_camera = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
        const KeyFrame key = render_key_frame(renderer, view, {room});
        RenderView live_view = view;
        live_view.world_from_camera.translation() += Eigen::Vector3d(0.03, -0.01, 0.02);
        const GreyImage live = render_grey(renderer, live_view, {room});
        const Eigen::Isometry3d live_from_key = live_view.world_from_camera.inverse() * view.world_from_camera;

        NidGpu gpu(context, 16, shader_kernel);
        gpu.set_key_frame(key.points);
        gpu.set_live_image(live);
        NidNative native_evaluator(16, 2);
        native_evaluator.set_key_frame(key.points);
        native_evaluator.set_live_image(live);
        std::vector<double> gpu_ms, wall_ms, gpu_histograms_ms, cpu_ms, native_ms, native_histograms_ms;
        for (int i = 0; i < options.warmup + options.iterations; ++i) {
            // The shader's evaluation as the tracker calls it (the chunk kernel: the joint
            // histogram, then the gradient pass), and its seven histograms.
            const auto start = std::chrono::steady_clock::now();
            const NidValue value = gpu.evaluate(view.intrinsics, live_from_key);
            const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            NidGpuTiming timing;
            const NidValue gpu_histograms = nid_from_histograms(gpu.histograms(view.intrinsics, live_from_key, &timing));
            const auto cpu_start = std::chrono::steady_clock::now();
            const NidValue reference = nid_from_histograms(nid_histograms_cpu(key.points, live, view.intrinsics, live_from_key, 16, 2));
            const double cpu = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cpu_start).count();
            const auto histograms_start = std::chrono::steady_clock::now();
            const NidValue native_histograms = nid_from_histograms(nid_histograms_native(key.points, live, view.intrinsics, live_from_key, 16, 2));
            const double histograms_wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - histograms_start).count();
            const auto native_start = std::chrono::steady_clock::now();
            const NidValue native = native_evaluator.evaluate(view.intrinsics, live_from_key);
            const double native_wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - native_start).count();
            for (const NidValue* v : {&value, &gpu_histograms, &native_histograms, &native}) {
                if (std::abs(v->nid - reference.nid) > 1e-4 || (v->gradient - reference.gradient).norm() > 1e-3 * reference.gradient.norm())
                    throw std::runtime_error("nid benchmark: a kernel and the reference disagree");
            }
            if (i < options.warmup) continue;
            if (timing.gpu_ms >= 0) gpu_ms.push_back(timing.gpu_ms);
            wall_ms.push_back(wall);
            gpu_histograms_ms.push_back(timing.wall_ms);
            cpu_ms.push_back(cpu);
            native_ms.push_back(native_wall);
            native_histograms_ms.push_back(histograms_wall);
        }
        const std::string name = std::to_string(w) + "x" + std::to_string(h);
        if (!gpu_ms.empty()) records.push_back({"nid", name, "gpu_ms", median(gpu_ms), "ms"});
        records.push_back({"nid", name, "wall_ms", median(wall_ms), "ms"});
        records.push_back({"nid", name, "histograms_wall_ms", median(gpu_histograms_ms), "ms"});
        records.push_back({"nid", name, "cpu_ref_ms", median(cpu_ms), "ms"});
        records.push_back({"nid", name, "ratio_gpu_to_cpu", median(wall_ms) / median(cpu_ms), "x"});
        records.push_back({"nid", name, "native_cpu_ms", median(native_ms), "ms"});
        records.push_back({"nid", name, "ratio_to_native", median(wall_ms) / median(native_ms), "x"});
        records.push_back({"nid", name, "native_histograms_ms", median(native_histograms_ms), "ms"});
        records.push_back({"nid", name, "key_pixels", double(key.points.points.size()), "pixels"});
        if (w != 320) continue;

        // Tracking at 320×240: a walk of frames 1 cm and 0.5° apart, each tracked from the
        // previous result (the constant-pose guess a tracker without an IMU would use), with the
        // device's default kernel (track_fps) and with its shader (track_fps_shader).
        const int frames = options.quick ? 3 : 12;
        std::vector<GreyImage> live_frames;
        std::vector<Pose> truths;
        for (int i = 0; i < frames; ++i) {
            RenderView v = view;
            v.world_from_camera.translation() += Eigen::Vector3d(0.01 * i, 0, 0.004 * i);
            v.world_from_camera.linear() = Eigen::AngleAxisd(0.5 * i * 3.14159265 / 180, Eigen::Vector3d::UnitY()) * view.world_from_camera.linear();
            truths.push_back(v.world_from_camera);
            live_frames.push_back(render_grey(renderer, v, {room}));
        }
        const NidKernel default_kernel = default_nid_kernel(context);
        std::vector<NidKernel> kernels = {default_kernel};
        if (shader_kernel != default_kernel) kernels.push_back(shader_kernel);
        for (const NidKernel kernel : kernels) {
            NidTrackerConfig config;
            config.kernel = kernel;
            NidTracker tracker(context, renderer, {room}, view.intrinsics, config);
            Pose guess = truths.front();
            int evaluations = 0;
            const auto start = std::chrono::steady_clock::now();
            for (int i = 0; i < frames; ++i) {
                const TrackingResult r = tracker.track(live_frames[static_cast<std::size_t>(i)], i / 25.0, guess);
                evaluations += r.evaluations;
                guess = r.world_from_camera;
            }
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double drift = (guess.translation() - truths.back().translation()).norm();
            if (drift > 0.02) throw std::runtime_error("nid benchmark: tracking drifted " + std::to_string(drift) + " m (" + nid_kernel_name(kernel) + ")");
            const bool shader = kernel != default_kernel;
            records.push_back({"nid", name, shader ? "evals_per_frame_shader" : "evals_per_frame", double(evaluations) / frames, "evaluations"});
            records.push_back({"nid", name, shader ? "track_fps_shader" : "track_fps", frames / seconds, "frames/s"});
        }
    }
    return records;
}

}  // namespace a4d::bench
