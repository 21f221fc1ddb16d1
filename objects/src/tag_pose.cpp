#include "attention4d/objects/tag_pose.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

cv::Mat camera_matrix(const CalibratedCamera& camera) {
    const PinholeIntrinsics& k = camera.intrinsics;
    return (cv::Mat_<double>(3, 3) << k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat distortion(const CalibratedCamera& camera) {
    cv::Mat d(1, static_cast<int>(camera.distortion.size()), CV_64F);
    for (std::size_t i = 0; i < camera.distortion.size(); ++i) d.at<double>(0, static_cast<int>(i)) = camera.distortion[i];
    return d;
}

Pose to_pose(const cv::Mat& rvec, const cv::Mat& tvec) {
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Eigen::Matrix3d rotation;
    cv::cv2eigen(r, rotation);
    Pose pose = Pose::Identity();
    pose.linear() = rotation;
    pose.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    return pose;
}

void to_vectors(const Pose& pose, cv::Mat& rvec, cv::Mat& tvec) {
    cv::Mat r;
    cv::eigen2cv(Eigen::Matrix3d(pose.linear()), r);
    cv::Rodrigues(r, rvec);
    tvec = (cv::Mat_<double>(3, 1) << pose.translation().x(), pose.translation().y(), pose.translation().z());
}

double rms(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const cv::Mat& rvec,
           const cv::Mat& tvec, const CalibratedCamera& camera) {
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, rvec, tvec, camera_matrix(camera), distortion(camera), projected);
    double sum = 0;
    for (std::size_t i = 0; i < image.size(); ++i) {
        const cv::Point2d d = projected[i] - image[i];
        sum += d.dot(d);
    }
    return std::sqrt(sum / double(image.size()));
}

// Initial poses of one square tag in its own frame: IPPE's two solutions for a planar square (the
// exact one and its mirror about the line of sight), best first. A small tag seen nearly face-on
// fits both almost equally well; which one is right, the board's other corners decide.
std::vector<Pose> square_poses(const TagDetection& detection, const CalibratedCamera& camera, double tag_size) {
    std::vector<cv::Point3d> object;
    for (const Eigen::Vector3d& c : tag_corners(tag_size)) object.emplace_back(c.x(), c.y(), c.z());
    std::vector<cv::Point2d> image;
    for (const Eigen::Vector2d& c : detection.corners) image.emplace_back(c.x(), c.y());
    // IPPE_SQUARE wants the corners as (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2): our order.
    std::vector<cv::Mat> rvecs, tvecs;
    cv::solvePnPGeneric(object, image, camera_matrix(camera), distortion(camera), rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
    std::vector<Pose> poses;
    for (std::size_t i = 0; i < rvecs.size(); ++i) poses.push_back(to_pose(rvecs[i], tvecs[i]));
    return poses;
}

}  // namespace

std::array<Eigen::Vector3d, 4> tag_corners(double tag_size) {
    const double h = 0.5 * tag_size;
    return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(-h, -h, 0)};
}

TagPose estimate_tag_pose(const TagDetection& detection, const CalibratedCamera& camera, double tag_size) {
    if (!(tag_size > 0)) throw Error("tag pose: the tag size must be a positive length in metres");
    TagBoard board;
    board.tag_size = tag_size;
    board.board_from_tag[detection.id] = Pose::Identity();
    const auto pose = estimate_board_pose({detection}, board, camera);
    if (!pose) throw Error("tag pose: no pose in front of the camera fits tag " + std::to_string(detection.id) + "'s corners");
    return *pose;
}

namespace {

// A detected tag's four corners: where the board puts them, and where the image has them.
void add_corners(const TagDetection& detection, const TagBoard& board, std::vector<cv::Point3d>& object, std::vector<cv::Point2d>& image) {
    for (std::size_t c = 0; c < 4; ++c) {
        const Eigen::Vector3d p = board.board_from_tag.at(detection.id) * tag_corners(board.tag_size)[c];
        object.emplace_back(p.x(), p.y(), p.z());
        image.emplace_back(detection.corners[c].x(), detection.corners[c].y());
    }
}

// The board's pose from these detections of its tags (each id at most once, every one the board's).
std::optional<TagPose> fit_board_pose(const std::vector<const TagDetection*>& detections, const TagBoard& board,
                                      const CalibratedCamera& camera) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    const TagDetection* seed = nullptr;
    for (const TagDetection* detection : detections) {
        add_corners(*detection, board, object, image);
        // The seed: the tag that looks largest in the image (best conditioned).
        auto area = [](const TagDetection& d) {
            const Eigen::Vector2d a = d.corners[2] - d.corners[0], b = d.corners[3] - d.corners[1];
            return std::abs(a.x() * b.y() - a.y() * b.x());
        };
        if (!seed || area(*detection) > area(*seed)) seed = detection;
    }
    if (!seed) return std::nullopt;
    std::optional<TagPose> best;
    for (const Pose& seed_pose : square_poses(*seed, camera, board.tag_size)) {
        // The seed tag's pose, moved to the board's frame.
        const Pose camera_from_board = seed_pose * board.board_from_tag.at(seed->id).inverse();
        cv::Mat rvec, tvec;
        to_vectors(camera_from_board, rvec, tvec);
        // Levenberg–Marquardt on all corners of all the board's tags seen, from each of IPPE's
        // solutions; the better fit wins.
        cv::solvePnPRefineLM(object, image, camera_matrix(camera), distortion(camera), rvec, tvec,
                             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
        TagPose pose;
        pose.camera_from_tag = to_pose(rvec, tvec);
        pose.reprojection_rms_px = rms(object, image, rvec, tvec, camera);
        if (pose.camera_from_tag.translation().z() > 0 && (!best || pose.reprojection_rms_px < best->reprojection_rms_px)) best = pose;
    }
    if (best) {
        best->tags_used = static_cast<int>(detections.size());
        for (const TagDetection* d : detections) best->fitted.push_back(*d);
    }
    return best;
}

// How far a detection's corners lie from where the board's pose puts its tag's, rms in pixels.
double tag_misfit(const TagDetection& detection, const TagPose& pose, const TagBoard& board, const CalibratedCamera& camera) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    add_corners(detection, board, object, image);
    cv::Mat rvec, tvec;
    to_vectors(pose.camera_from_tag, rvec, tvec);
    return rms(object, image, rvec, tvec, camera);
}

}  // namespace

std::optional<TagPose> estimate_board_pose(const std::vector<TagDetection>& detections, const TagBoard& board,
                                           const CalibratedCamera& camera) {
    if (!(board.tag_size > 0)) throw Error("tag pose: the tag size must be a positive length in metres");
    // The board's ids among the detections. A tag elsewhere in view may share an id with the
    // board (tag 0 of the same family is everywhere in labs): an id seen twice is taken where
    // the board's other tags put it, and only if it lies there.
    std::map<int, std::vector<const TagDetection*>> by_id;
    for (const TagDetection& detection : detections)
        if (board.board_from_tag.count(detection.id)) by_id[detection.id].push_back(&detection);
    std::vector<const TagDetection*> unique;
    bool duplicates = false;
    for (const auto& [id, seen] : by_id) {
        if (seen.size() == 1) unique.push_back(seen.front());
        duplicates |= seen.size() > 1;
    }
    if (!duplicates) return fit_board_pose(unique, board, camera);
    const std::optional<TagPose> from_unique = fit_board_pose(unique, board, camera);
    std::vector<const TagDetection*> chosen = unique;
    for (const auto& [id, seen] : by_id) {
        if (seen.size() == 1) continue;
        if (!from_unique) {
            // Nothing to check against: the most decisive of each id's detections.
            chosen.push_back(*std::max_element(seen.begin(), seen.end(), [](const TagDetection* a, const TagDetection* b) {
                return a->decision_margin < b->decision_margin;
            }));
            continue;
        }
        const TagDetection* best = nullptr;
        double best_misfit = 0;
        for (const TagDetection* d : seen) {
            const double misfit = tag_misfit(*d, *from_unique, board, camera);
            if (!best || misfit < best_misfit) best = d, best_misfit = misfit;
        }
        if (best_misfit < std::max(2.0, 4.0 * from_unique->reprojection_rms_px)) chosen.push_back(best);
    }
    return chosen.size() == unique.size() ? from_unique : fit_board_pose(chosen, board, camera);
}

}  // namespace a4d
