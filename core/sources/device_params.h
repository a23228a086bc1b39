#pragma once
// Settings of the live devices (Kinect v1 through libfreenect, OpenNI2).
#include <string>

#include "core/params/param.h"

namespace opensf {

struct FreenectParams {
  std::string depth_format = "mm";
  double tilt_degrees = 0.0;
  bool color = false;

  void visit(const ParamVisitor& v) {
    v({.key = "freenect.depth_format", .label = "Depth format",
       .doc = "mm: libfreenect converts with the device's own calibration; registered: the same, "
              "aligned to the colour camera; raw11: raw 11-bit disparity converted here (what "
              "fakenect dumps hold).",
       .choices = {"mm", "registered", "raw11"}},
      &depth_format);
    v({.key = "freenect.tilt_degrees", .label = "Tilt", .unit = "deg",
       .doc = "Kinect v1 tilt motor angle (the manual's setMotorAngle).", .min = -30, .max = 30,
       .step = 1, .manual = "setMotorAngle"},
      &tilt_degrees);
    v({.key = "freenect.color", .label = "Colour stream",
       .doc = "Also stream the RGB camera (640x480) beside depth."},
      &color);
  }
};

struct OpenNIParams {
  std::string resolution = "640x480";
  int fps = 30;
  bool color = false;
  bool register_depth = false;
  bool mirror = false;

  void visit(const ParamVisitor& v) {
    v({.key = "openni.resolution", .label = "Depth resolution", .unit = "px",
       .doc = "Depth video mode of an OpenNI2 device (the nearest mode the device offers is used).",
       .choices = {"640x480", "320x240", "160x120"}},
      &resolution);
    v({.key = "openni.fps", .label = "Frame rate", .unit = "fps",
       .doc = "Depth frame rate of an OpenNI2 device (the nearest mode the device offers is used).",
       .min = 1, .max = 120, .step = 1},
      &fps);
    v({.key = "openni.color", .label = "Colour stream",
       .doc = "Also stream the colour camera of an OpenNI2 device."},
      &color);
    v({.key = "openni.register_depth", .label = "Register depth to colour",
       .doc = "Align the depth image to the colour camera (the manual's setRegisterDepth).",
       .manual = "setRegisterDepth"},
      &register_depth);
    v({.key = "openni.mirror", .label = "Mirror",
       .doc = "Mirror the images left to right, as a mirror would show the user."},
      &mirror);
  }
};

}  // namespace opensf
