# The 3D gaze layer: camera rays of gaze samples, hits through the ID render pass (or Embree, for
# the feature baseline), exact points.
a4d_module(gaze
  SOURCES
    src/aoi_labels.cpp
    src/aoi_metrics.cpp
    src/attention_export.cpp
    src/attention_texture.cpp
    src/embree_gaze_caster.cpp
    src/embree_scene.cpp
    src/fixation_filter.cpp
    src/event_tables.cpp
    src/foveal_attention.cpp
    src/gaze_hit.cpp
    src/gaze_hits_writer.cpp
  COMPONENTS engine
  PUBLIC Eigen3::Eigen
  PRIVATE embree nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc TIFF::TIFF)
target_include_directories(attention4d_gaze PRIVATE ${PROJECT_SOURCE_DIR}/shaders/include)
