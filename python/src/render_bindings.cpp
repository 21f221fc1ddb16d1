// The ID pass from Python: a Renderer holds the device and a map; render() gives the ID images as
// numpy arrays (the vectors the engine read back, handed over without a copy), gaze_hits() looks
// up arbitrary gaze rays in it.
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/pipeline/scene_loading.hpp"
#include "bindings.hpp"
#include "pose_conversion.hpp"

namespace py = pybind11;

namespace a4d::python {

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A height × width (× channels) array over the vector's own memory, which the array now owns.
template <class T>
py::array image_of(std::vector<T>&& values, std::uint32_t width, std::uint32_t height, std::size_t channels = 1) {
    auto* owned = new std::vector<T>(std::move(values));
    py::capsule release(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    const auto element = static_cast<py::ssize_t>(sizeof(T)), c = static_cast<py::ssize_t>(channels);
    std::vector<py::ssize_t> shape{height, width}, strides{static_cast<py::ssize_t>(width) * c * element, c * element};
    if (channels > 1) shape.push_back(c), strides.push_back(element);
    return py::array(py::dtype::of<T>(), shape, strides, owned->data(), release);
}

// Intrinsics from [fx, fy, cx, cy] (skew 0) and (width, height).
PinholeIntrinsics intrinsics_of(const std::vector<double>& k, const std::pair<std::uint32_t, std::uint32_t>& size) {
    if (k.size() != 4 && k.size() != 5) throw Error("intrinsics are [fx, fy, cx, cy] (or with skew, 5 numbers)");
    if (size.first == 0 || size.second == 0) throw Error("size is (width, height) in pixels, both positive");
    return {k[0], k[1], k[2], k[3], k.size() == 5 ? k[4] : 0.0, size.first, size.second};
}

// A camera as inspect() describes one: fx, fy, cx, cy, width, height and optional skew, distortion.
CalibratedCamera camera_of(const py::dict& camera) {
    const auto number = [&](const char* key) {
        if (!camera.contains(key)) throw Error(std::string("the camera has no \"") + key + "\" (fx, fy, cx, cy, width, height are needed)");
        return camera[key].cast<double>();
    };
    CalibratedCamera c;
    c.intrinsics = {number("fx"), number("fy"), number("cx"), number("cy"), camera.contains("skew") ? number("skew") : 0.0,
                    static_cast<std::uint32_t>(number("width")), static_cast<std::uint32_t>(number("height"))};
    if (camera.contains("distortion")) c.distortion = camera["distortion"].cast<std::vector<double>>();
    return c;
}

class Renderer {
public:
    explicit Renderer(const std::string& map) : map_(load_map(map)), context_(Context::create()), renderer_(*context_) {
        map_instance_.model = renderer_.add_model(map_);
    }

    py::dict render(const Doubles& pose, const std::vector<double>& intrinsics, const std::pair<std::uint32_t, std::uint32_t>& size, double near,
                    bool colour) {
        RenderView view;
        view.intrinsics = intrinsics_of(intrinsics, size);
        view.world_from_camera = to_pose(pose);
        view.near = near;
        view.colour = colour;
        IdPatch image;
        {
            py::gil_scoped_release unlocked;
            image = renderer_.render_full(view, {map_instance_});
        }
        const std::uint32_t w = image.rect.width, h = image.rect.height;
        std::vector<float> depth(image.depth_z.begin(), image.depth_z.end());
        py::dict out;
        out["texel"] = image_of(std::move(image.texel), w, h);
        out["object"] = image_of(std::move(image.object), w, h);
        out["primitive"] = image_of(std::move(image.primitive), w, h);
        out["category"] = image_of(std::move(image.category), w, h);
        out["depth"] = image_of(std::move(depth), w, h);
        if (colour) {
            std::vector<std::uint8_t> rgba(image.colour.size() * 4);
            std::memcpy(rgba.data(), image.colour.data(), rgba.size());
            out["colour"] = image_of(std::move(rgba), w, h, 4);
        }
        return out;
    }

    py::dict gaze_hits(const Doubles& poses, const Doubles& pixels, const py::dict& camera) {
        const std::vector<Pose> world_from_camera = to_poses(poses);
        if (pixels.ndim() != 2 || pixels.shape(1) != 2 || static_cast<std::size_t>(pixels.shape(0)) != world_from_camera.size()) {
            throw Error("gaze pixels are an N x 2 array (x, y in the distorted scene image), one row per pose");
        }
        std::vector<GazeQuery> queries(world_from_camera.size());
        for (std::size_t i = 0; i < queries.size(); ++i) {
            queries[i].pixel = Eigen::Vector2d(pixels.at(static_cast<py::ssize_t>(i), 0), pixels.at(static_cast<py::ssize_t>(i), 1));
            queries[i].valid_gaze = queries[i].pixel.allFinite();
            queries[i].world_from_camera = world_from_camera[i];
        }
        const CalibratedCamera scene_camera = camera_of(camera);  // read while the GIL is held
        std::vector<GazeHit> hits;
        {
            py::gil_scoped_release unlocked;
            GazeHitLookup lookup(renderer_, scene_camera);
            hits = lookup.lookup(queries, {map_instance_});
        }
        const auto n = static_cast<py::ssize_t>(hits.size());
        py::array_t<std::uint32_t> object(n), primitive(n), part(n), source_triangle(n), texel(n), category(n);
        py::array_t<double> x(n), y(n), z(n), distance(n);
        py::list status;
        for (py::ssize_t i = 0; i < n; ++i) {
            const GazeHit& hit = hits[static_cast<std::size_t>(i)];
            status.append(to_string(hit.status));
            object.mutable_at(i) = hit.object_id, primitive.mutable_at(i) = hit.primitive, part.mutable_at(i) = hit.part;
            source_triangle.mutable_at(i) = hit.source_triangle, texel.mutable_at(i) = hit.texel, category.mutable_at(i) = hit.category;
            x.mutable_at(i) = hit.world_point.x(), y.mutable_at(i) = hit.world_point.y(), z.mutable_at(i) = hit.world_point.z();
            distance.mutable_at(i) = hit.distance;
        }
        py::dict out;
        out["status"] = status;
        out["object_id"] = object;
        out["category"] = category;
        out["part"] = part;
        out["primitive"] = primitive;
        out["source_triangle"] = source_triangle;
        out["texel"] = texel;
        out["world_x_m"] = x;
        out["world_y_m"] = y;
        out["world_z_m"] = z;
        out["distance_m"] = distance;
        return out;
    }

private:
    std::shared_ptr<const SceneData> map_;
    std::unique_ptr<Context> context_;
    OffscreenRenderer renderer_;
    DrawInstance map_instance_;
};

// The false colours `a4d render` draws an id image in (RGB), for comparing with its pictures.
py::array id_colours(const py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>& ids) {
    std::vector<py::ssize_t> shape(ids.shape(), ids.shape() + ids.ndim());
    shape.push_back(3);
    py::array_t<std::uint8_t> out(shape);
    std::uint8_t* rgb = out.mutable_data();
    for (py::ssize_t i = 0; i < ids.size(); ++i) {
        std::uint8_t rgba[4];
        id_colour(ids.data()[i], rgba);
        std::memcpy(rgb + i * 3, rgba, 3);
    }
    return out;
}

}  // namespace

void bind_render(py::module_& m) {
    py::class_<Renderer>(m, "Renderer")
        .def(py::init<const std::string&>(), py::arg("map"))
        .def("render", &Renderer::render, py::arg("pose"), py::arg("intrinsics"), py::arg("size"), py::arg("near"), py::arg("colour"))
        .def("gaze_hits", &Renderer::gaze_hits, py::arg("poses"), py::arg("pixels"), py::arg("camera"));
    m.def("id_colours", &id_colours, py::arg("ids"));
}

}  // namespace a4d::python
