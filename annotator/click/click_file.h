#pragma once
// The clicks file of the annotator (docs/annotator.md "Clicks file"): JSONL, one line per frame, each the
// joints a person clicked on that frame (thesis §4.1.1: left button = visible, right button =
// occluded). One line:
//   {"frame": "00000042",
//    "clicks": [{"joint": "wrist", "u": 151.0, "v": 180.5, "visible": true},
//               {"joint": 8, "u": 140.2, "v": 61.0, "visible": false}, ...]}
// frame: the dataset frame id (frames.jsonl "id"), or its global index as an integer.
// joint: a canonical joint name (render/hand/skeleton.h: "wrist", "thumb_cmc", ..., "little_tip")
//        or its index 0..20. u, v: pixels (pixel centres at integers, camera.h). visible: bool.
// Joints not listed were not clicked. Blank lines are skipped. A frame may appear once, a joint
// once per frame. Every error names file:line: "clicks.jsonl:7: clicks[2].joint 'indx_tip': expected
// a joint name (wrist, thumb_cmc, ..., little_tip) or an index 0..20".
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/hand/skeleton.h"

namespace handforge::annotator {

struct Click {
  double u = 0.0, v = 0.0;  // px
  bool visible = true;      // true: left click, depth is read there; false: occluded, 2D only
  bool operator==(const Click&) const = default;
};

struct FrameClicks {
  std::string frame;  // dataset frame id (zero-padded, generator::frame_id)
  std::array<std::optional<Click>, render::kJointCount> joints{};
  std::string where;  // "clicks.jsonl:7", for messages about this frame's clicks

  int count() const;          // clicked joints
  int visible_count() const;  // of which visible
  bool operator==(const FrameClicks& o) const { return frame == o.frame && joints == o.joints; }
};

// Parses one line (not blank). `where` ("clicks.jsonl:7") prefixes every error.
FrameClicks parse_clicks_line(const std::string& line, const std::string& where);
// The line parse_clicks_line reads back (compact JSON, joints in canonical order, by name).
std::string clicks_line(const FrameClicks& clicks);

// Every frame of a clicks file, in file order. Throws Error naming file:line on a malformed line, an
// unknown joint, a duplicate frame or joint, a non-finite coordinate; and naming the file when it
// cannot be read.
std::vector<FrameClicks> read_clicks_file(const std::string& path);
// Writes the frames as a clicks file (atomic).
void write_clicks_file(const std::string& path, const std::vector<FrameClicks>& frames);

}  // namespace handforge::annotator
