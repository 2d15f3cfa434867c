// The exact Euclidean distance transform of a silhouette mask, for the forward
// silhouette term (camera_frame.h: PreparedCamera::distance_px).
//
// Output: CV_32FC1, per pixel the Euclidean distance in pixels from its centre
// to the nearest foreground (non-zero) pixel's centre: 0 on the silhouette. The
// squared distance is found exactly in integers and the result is
// sqrtf(squared distance), which is what cv::distanceTransform(complement,
// DIST_L2, DIST_MASK_PRECISE) returns too, bit for bit (tests compare them).
//
// Why not cv::distanceTransform: it was 57 % of image preparation. Here the
// second pass (Felzenszwalb and Huttenlocher's lower envelope of parabolas,
// "Distance Transforms of Sampled Functions", 2012) builds each row's envelope
// only from the columns that hold foreground at all: the silhouette spans a
// fraction of the image's width, and columns without foreground contribute no
// parabola. The intersections are compared as exact fractions of integers.
//
// A mask without foreground gives every pixel +infinity (there is no nearest
// pixel); callers choose what stands in for it.
#pragma once

#include <opencv2/core.hpp>

namespace sfsat {

// mask: CV_8UC1, non-zero = foreground, smaller than 32768 x 32768. *distance_px is (re)allocated
// to the mask's size, CV_32FC1.
void DistanceToForeground(const cv::Mat& mask, cv::Mat* distance_px);

}  // namespace sfsat
