# Objects that move in the map: AprilTag-tracked rigid objects, pose streams, skinned people.
a4d_module(objects
  SOURCES
    src/object_config.cpp
    src/joint_stream.cpp
    src/json_fields.cpp
    src/object_scene.cpp
    src/pose_stream.cpp
    src/pose_track.cpp
    src/tag_detector.cpp
    src/tag_edge_refinement.cpp
    src/tag_family.cpp
    src/tag_board_model.cpp
    src/tag_pose.cpp
    src/transfer_curve.cpp
    src/wearer_body.cpp
  COMPONENTS engine gaze recordings
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE apriltag::apriltag apriltag::apriltag-utils opencv_calib3d nlohmann_json::nlohmann_json)
