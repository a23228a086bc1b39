#include "ui/gl/screenshot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "ui/gl/gl.h"

namespace opensf::ui {

void saveWindowScreenshot(const std::filesystem::path& file, int width, int height) {
  cv::Mat rgb(height, width, CV_8UC3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::flip(bgr, bgr, 0);  // GL rows go bottom-up
  bool written = false;
  try {
    written = cv::imwrite(file.string(), bgr);
  } catch (const cv::Exception& e) {
    throw Error("cannot write screenshot " + file.string() + ": " + e.what());
  }
  if (!written) throw Error("cannot write screenshot " + file.string() + " (is the folder there and writable?)");
}

}  // namespace opensf::ui
