#pragma once
// The camera view of a traced episode as a video, like the seed's Fig. 1: each frame enlarged,
// the carpet grid drawn over it as squares whose size grows with C (large squares are obstacles),
// detected targets outlined, and the tracked target's template boxed. The frames are run through
// the same perception as the services (a fresh MobileFeatureExtractor, in order), so the video
// shows what the robot saw and how it read it.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace pursuit::robots::mobile {

// Writes `path` (.avi, MJPG) at `fps`; throws std::runtime_error naming the path when it cannot.
// Empty frames are skipped. Returns the frames written.
int WriteCameraVideo(const std::string& path, const std::vector<cv::Mat>& frames, double fps);

}  // namespace pursuit::robots::mobile
