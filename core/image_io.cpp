// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace phenoarm::core {

Result<Image8> readImage(const std::filesystem::path& path, bool grey) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return makeError(ErrorCode::NotFound,
                     "Image " + path.string() + " does not exist; check the path.");
  }
  cv::Mat mat = cv::imread(path.string(), grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (mat.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     "Image " + path.string() + " could not be decoded; use PNG, JPEG or TIFF.");
  }
  if (!grey) cv::cvtColor(mat, mat, cv::COLOR_BGR2RGB);
  Image8 image = Image8::zeros(mat.cols, mat.rows, mat.channels());
  cv::Mat view(mat.rows, mat.cols, mat.type(), image.pixels.data());
  mat.copyTo(view);
  return image;
}

Result<Image8> decodeImage(const std::string& bytes, const std::string& origin) {
  const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  cv::Mat mat = bytes.empty() ? cv::Mat() : cv::imdecode(buf, cv::IMREAD_COLOR);
  if (mat.empty()) {
    return makeError(ErrorCode::InvalidInput, "Image " + origin +
                                                  " could not be decoded; if it is a RAW file, set "
                                                  "the camera's image format to JPEG.");
  }
  cv::cvtColor(mat, mat, cv::COLOR_BGR2RGB);
  Image8 image = Image8::zeros(mat.cols, mat.rows, 3);
  cv::Mat view(mat.rows, mat.cols, CV_8UC3, image.pixels.data());
  mat.copyTo(view);
  return image;
}

Status writeImage(const std::filesystem::path& path, const Image8& image) {
  if (image.empty() || (image.channels != 1 && image.channels != 3)) {
    return makeError(ErrorCode::InvalidInput, "Cannot write " + path.string() +
                                                  ": the image is empty or not 1 or 3 channels.");
  }
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const cv::Mat view(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat out;
  if (image.channels == 3) {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view;
  }
  try {
    if (!cv::imwrite(path.string(), out)) {
      return makeError(ErrorCode::Io,
                       "Could not write image " + path.string() + "; check the folder.");
    }
  } catch (const cv::Exception&) {
    // OpenCV throws for an extension it has no encoder for.
    return makeError(ErrorCode::InvalidInput, "Cannot write " + path.string() +
                                                  ": unknown image extension; use .png or .jpg.");
  }
  return Ok{};
}

}  // namespace phenoarm::core
