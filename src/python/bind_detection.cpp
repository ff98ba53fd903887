// fapbayes._fapbayes, detection: Faces found in photographs (dlib): boxes and landmarks.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "convert.hpp"
#include "core/error.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes::python {

void BindDetection(py::module_& m) {
  py::class_<FaceLandmarker>(m, "FaceLandmarker")
      .def(py::init([](const std::string& predictor, int upsample, double threshold) {
             if (upsample < 0 || upsample > 3) ValueError("upsample: expected 0 to 3, found " + std::to_string(upsample));
             DetectOptions o;
             o.predictor = predictor.empty() ? kDefaultPredictorPath : predictor;
             o.upsample = upsample;
             o.threshold = threshold;
             py::gil_scoped_release release;
             return std::make_unique<FaceLandmarker>(o);
           }),
           py::arg("predictor") = "", py::arg("upsample") = 1, py::arg("threshold") = 0.0)
      .def(
          "detect",
          [](const FaceLandmarker& landmarker, py::handle image, const std::string& name) {
            if (!py::isinstance<py::array>(image) || py::reinterpret_borrow<py::array>(image).dtype().kind() != 'u' ||
                py::reinterpret_borrow<py::array>(image).itemsize() != 1) {
              ValueError("image: expected a numpy array of dtype uint8, shape (H, W) or (H, W, 3)");
            }
            const py::array_t<std::uint8_t> a = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);  // copies a strided view
            if (!((a.ndim() == 2) || (a.ndim() == 3 && a.shape(2) == 3)) || a.shape(0) < 1 || a.shape(1) < 1) {
              ValueError("image: expected shape (H, W) or (H, W, 3), found " + ShapeText(a));
            }
            ImageFaces faces;
            {
              py::gil_scoped_release release;
              const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
              cv::Mat bgr;
              if (a.ndim() == 2) {
                cv::cvtColor(cv::Mat(rows, cols, CV_8UC1, const_cast<std::uint8_t*>(a.data())), bgr, cv::COLOR_GRAY2BGR);
              } else {
                bgr = cv::Mat(rows, cols, CV_8UC3, const_cast<std::uint8_t*>(a.data()));
              }
              faces = landmarker.DetectImage(bgr, name);
            }
            std::vector<const LandmarkSet*> sets;
            const auto k = static_cast<py::ssize_t>(faces.faces.size());
            py::array_t<double> boxes({k, py::ssize_t{4}}), scores(k);
            for (py::ssize_t j = 0; j < k; ++j) {
              const LandmarkSet& s = faces.faces[static_cast<std::size_t>(j)];
              sets.push_back(&s);
              const FaceBox& b = *s.box;
              double* row = boxes.mutable_data() + j * 4;
              row[0] = b.left;
              row[1] = b.top;
              row[2] = b.width;
              row[3] = b.height;
              scores.mutable_data()[j] = b.score.value_or(std::nan(""));
            }
            py::dict out;
            out["landmarks"] = ArrayFromSets(sets);
            out["boxes"] = boxes;
            out["scores"] = scores;
            return out;
          },
          py::arg("image"), py::arg("name") = "image");

  m.def("read_image", [](const std::string& path) {
    cv::Mat rgb;
    {
      py::gil_scoped_release release;
      cv::cvtColor(ReadImage(path), rgb, cv::COLOR_BGR2RGB);
    }
    py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(rgb.rows), static_cast<py::ssize_t>(rgb.cols), py::ssize_t{3}});
    for (int r = 0; r < rgb.rows; ++r) std::copy(rgb.ptr<std::uint8_t>(r), rgb.ptr<std::uint8_t>(r) + rgb.cols * 3, out.mutable_data() + static_cast<std::size_t>(r) * rgb.cols * 3);
    return out;
  });
}

}  // namespace fapbayes::python
