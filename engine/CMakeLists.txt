a4d_module(engine
  SOURCES
    src/barriers.cpp
    src/buffer.cpp
    src/command_runner.cpp
    src/compute_pipeline.cpp
    src/context.cpp
    src/depth_to_z.cpp
    src/descriptors.cpp
    src/device_report.cpp
    src/error.cpp
    src/gltf_loader.cpp
    src/gltf_writer.cpp
    src/gpu_profiler.cpp
    src/gpu_scene.cpp
    src/id_readback.cpp
    src/id_renderer.cpp
    src/id_targets.cpp
    src/image.cpp
    src/image_export.cpp
    src/lod_cache.cpp
    src/memory_allocator.cpp
    src/mesh_lod.cpp
    src/normal_cones.cpp
    src/offscreen_renderer.cpp
    src/png_encoder.cpp
    src/procedural_figure.cpp
    src/procedural_scenes.cpp
    src/scene_data.cpp
    src/scene_merge.cpp
    src/shader_module.cpp
    src/skinning.cpp
    src/texel_buffer_view.cpp
    src/upload.cpp
    src/validation_log.cpp
    src/vulkan_functions.cpp
  COMPONENTS core
  PUBLIC Vulkan::Vulkan Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF ZLIB::ZLIB meshoptimizer::meshoptimizer ${A4D_STB_LIBRARY})
target_include_directories(attention4d_engine PRIVATE ${A4D_STB_INCLUDE_DIR})
a4d_embed_shaders(attention4d_engine
  ${PROJECT_SOURCE_DIR}/shaders/id_pass.vert
  ${PROJECT_SOURCE_DIR}/shaders/id_pass_skinned.vert
  ${PROJECT_SOURCE_DIR}/shaders/id_pass.frag
  ${PROJECT_SOURCE_DIR}/shaders/depth_to_z.comp)
