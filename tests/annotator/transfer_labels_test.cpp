#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "annotator/transfer/label_transfer.h"
#include "tests/annotator/rendered_hand_fixture.h"

namespace handforge::annotator {
namespace {

TEST(TransferLabels, RenderedFrameReproducesItsLabels) {
  const auto h = testing::render_hand("point", {0, 20, -30}, 0.40);
  const cv::Mat1b& labels = h.result.image.labels;
  cv::Mat1b foreground = labels > 0;
  LabelTransferStats s;
  const cv::Mat1b out = transfer_labels(labels, foreground, {}, &s);
  EXPECT_EQ(cv::countNonZero(out != labels), 0);
  EXPECT_EQ(s.inside, s.foreground);
  EXPECT_GT(s.foreground, 1000);
}

TEST(TransferLabels, ForegroundOutsideTheSilhouetteTakesTheNearestRenderedLabel) {
  const auto h = testing::render_hand("open", {0, 0, 0}, 0.40);
  const cv::Mat1b& truth = h.result.image.labels;
  // The fit's rendering is eroded by 2 px (a slightly thinner model): the real foreground is wider.
  cv::Mat1b eroded_mask;
  cv::erode(truth > 0, eroded_mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::Mat1b rendered(truth.size(), uint8_t{0});
  truth.copyTo(rendered, eroded_mask);
  LabelTransferStats s;
  const cv::Mat1b out = transfer_labels(rendered, truth > 0, {}, &s);
  EXPECT_GT(s.nearest, 200);
  EXPECT_EQ(cv::countNonZero((out == 0) & (truth > 0)), 0);  // every foreground pixel labelled
  EXPECT_EQ(cv::countNonZero((out > 0) & (truth == 0)), 0);  // nothing outside the foreground
  // Most rim pixels get the true part back (errors only where two parts meet at the rim).
  const int wrong = cv::countNonZero(out != truth);
  EXPECT_LT(wrong, 0.15 * s.nearest) << wrong << " of " << s.nearest;
  // Nearest really is nearest: a far blob stays unlabelled.
  cv::Mat1b fg = truth > 0;
  fg(cv::Rect(0, 0, 5, 5)) = 255;
  LabelTransferOptions o;
  o.max_distance_px = 20;
  const cv::Mat1b far = transfer_labels(rendered, fg, o, &s);
  EXPECT_EQ(cv::countNonZero(far(cv::Rect(0, 0, 5, 5))), 0);
  EXPECT_EQ(s.unreached, 25);
}

TEST(TransferLabels, NothingRenderedLeavesEverythingUnreached) {
  cv::Mat1b none(20, 20, uint8_t{0}), fg(20, 20, uint8_t{255});
  LabelTransferStats s;
  const cv::Mat1b out = transfer_labels(none, fg, {}, &s);
  EXPECT_EQ(cv::countNonZero(out), 0);
  EXPECT_EQ(s.unreached, 400);
}

}  // namespace
}  // namespace handforge::annotator
