# Objects that move in the map: AprilTag-tracked rigid objects, pose streams, skinned people.
a4d_module(objects
  SOURCES
    src/tag_detector.cpp
    src/tag_family.cpp
    src/tag_pose.cpp
  PUBLIC attention4d::engine Eigen3::Eigen opencv_core
  PRIVATE apriltag::apriltag apriltag::apriltag-utils opencv_calib3d)
