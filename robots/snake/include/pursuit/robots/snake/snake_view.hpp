#pragma once
// Top views of the snake world for reports, drawn with OpenCV: a whole-episode trajectory plot in
// the manner of seed 002 Fig. 5.8 (PNG), and an episode video (top view that follows the head
// beside the head's 32x32 sensor image).
//
// View conventions: world frame x forward (at reset), y left, metres, seen from above with +x to
// the right and +y up (so the view is not mirrored), equal scale on both axes. Colours (BGR):
// target path kSnakeTargetPathBgr, head path kSnakeHeadPathBgr, snake body kSnakeBodyBgr, target
// disc (video) pure red.
//
// Video container and codec, chosen by the path's extension (checked on Debian 12's OpenCV 4.6
// with its FFmpeg 5.1 backend, no extra packages): .avi (recommended) Motion-JPEG (fourcc MJPG)
// through the FFmpeg backend, falling back to OpenCV's built-in MJPEG writer
// (cv::CAP_OPENCV_MJPEG, which needs no external codec at all); .mp4 MPEG-4 Part 2 (fourcc mp4v)
// through FFmpeg, since MP4 does not take MJPG; any other extension MJPG through FFmpeg (.mkv
// works). Both .avi and .mp4 read back with cv::VideoCapture with the exact frame count. The
// GStreamer backend is never used (its writer fails an assertion on these machines).

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

namespace pursuit::eval {

inline const cv::Scalar kSnakeTargetPathBgr{40, 40, 220};  // red
inline const cv::Scalar kSnakeHeadPathBgr{200, 110, 20};   // blue
inline const cv::Scalar kSnakeBodyBgr{120, 120, 120};      // grey

// One control step, world frame (x forward, y left, metres).
struct SnakeViewState {
  std::vector<cv::Point2d> links;  // link centres, head first
  cv::Point2d target;
};

// The whole episode like seed 002 Fig. 5.8: the target path and the head path (link 0), with the
// snake body drawn at a few instants (first step, last step and evenly between) and, at the same
// instants, a dot on each path labelled with the step index, so one sees where the head was when
// the target was at each dot; axis ticks in metres, equal aspect, a legend. Non-finite points are
// skipped; an empty episode gives empty axes. CV_8UC3; its size follows the data's aspect (plot
// box at most 820x620 px, at least 300 px either way).
cv::Mat RenderSnakeTrajectory(const std::vector<SnakeViewState>& steps, const std::string& title);

// RenderSnakeTrajectory written to `path` (cv::imwrite: the format follows the extension, so give
// .png). Throws std::runtime_error naming the path on failure.
void WriteSnakeTrajectoryPlot(const std::string& path, const std::vector<SnakeViewState>& steps,
                              const std::string& title);

// A video of an episode, one frame per AddFrame: on the left a panel_px square top view centred
// on the head (12 m across, 1 m grid) with the target and head paths so far, the body, and the
// target as a red disc of its 0.5 m radius (an arrow at the edge when it is out of view); on the
// right the sensor image scaled up with nearest-neighbour by the largest whole factor that fits
// a panel_px square (x11 for 32x32 in 360 px), centred on black; below them a
// caption "step k  t = k / fps s  d = ... m" (the time is the control time when fps is 1 / control
// period, e.g. the default 20 fps for seed 002's 50 ms steps). Frames are 2 panel_px wide and
// panel_px + 36 high. Not copyable.
class SnakeVideoWriter {
 public:
  // Opens the file (container and codec in the header comment). Throws std::invalid_argument for
  // fps <= 0 or panel_px outside [96, 2048], std::runtime_error naming the path if no writer opens.
  explicit SnakeVideoWriter(const std::string& path, double fps = 20.0, int panel_px = 360);
  ~SnakeVideoWriter();  // Close()s
  SnakeVideoWriter(const SnakeVideoWriter&) = delete;
  SnakeVideoWriter& operator=(const SnakeVideoWriter&) = delete;

  // `sensor_bgr`: CV_8UC3 (BGR) or CV_8UC1, any size; empty draws a black panel. Throws
  // std::invalid_argument for another type and std::logic_error after Close().
  void AddFrame(const SnakeViewState& state, const cv::Mat& sensor_bgr);
  // Finishes the file; idempotent.
  void Close();
  int Frames() const;
  cv::Size FrameSize() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pursuit::eval
