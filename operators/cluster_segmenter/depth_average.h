// The static scene behind a stream of depth frames: per pixel, the running mean of the frames in
// which it stayed within the sensor's noise of that mean, over at most `max_frames` frames. The
// objects on the floor do not move while the person points at them, and a depth sensor's noise is
// mostly independent from frame to frame (Kinect v2: time-of-flight), so averaging n frames
// divides it by sqrt(n): at 3 m the simulator's 13.5 mm per pixel becomes 4.8 mm over 8 frames,
// enough to see the crease between two cans 8 pixels wide (organized.h). A pixel that changes by
// more than the noise allows (the person, the robot's own motion) starts again from its new
// value, so nothing that moves is smeared; a pixel without a measurement keeps its last mean and
// does not count.
#pragma once

#include <cstdint>
#include <vector>

namespace deixis::seg {

class DepthAverage {
 public:
  // noise_m: the depth noise (one standard deviation) at 1 m, growing as z² (OrganizedOptions).
  DepthAverage(int max_frames, float noise_m)
      : max_frames_(max_frames < 1 ? 1 : max_frames), noise_m_(noise_m) {}

  // One frame, millimetres, 0 where there is no measurement. A frame of another size starts over.
  void Add(const uint16_t* depth_mm, int width, int height);
  void Clear();

  int width() const { return width_; }
  int height() const { return height_; }
  // The averaged image (mm, rounded; 0 where no frame has measured the pixel yet).
  const std::vector<uint16_t>& depth() const { return depth_; }
  // Per pixel: how many frames its mean holds (0 to max_frames).
  const std::vector<uint8_t>& frames() const { return count_; }

 private:
  int max_frames_;
  float noise_m_;
  int width_ = 0, height_ = 0;
  std::vector<float> mean_;
  std::vector<uint8_t> count_;
  std::vector<uint16_t> depth_;
};

}  // namespace deixis::seg
