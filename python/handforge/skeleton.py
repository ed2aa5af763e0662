"""Names and orders of the canonical hand (render/hand/skeleton.h, render/hand/pose.h)."""

# canonical21: 0 wrist; thumb 1-4 cmc mcp ip tip; index, middle, ring, little: mcp pip dip tip.
JOINT_NAMES = (
    "wrist",
    "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip",
    "index_mcp", "index_pip", "index_dip", "index_tip",
    "middle_mcp", "middle_pip", "middle_dip", "middle_tip",
    "ring_mcp", "ring_pip", "ring_dip", "ring_tip",
    "little_mcp", "little_pip", "little_dip", "little_tip",
)
JOINT_COUNT = len(JOINT_NAMES)

# The 20 articulation angles of the 26-DoF model, then the optional thumb MCP abduction.
ANGLE_NAMES = (
    "thumb_cmc_flex", "thumb_cmc_abd", "thumb_mcp_flex", "thumb_ip_flex",
    "index_mcp_flex", "index_mcp_abd", "index_pip_flex", "index_dip_flex",
    "middle_mcp_flex", "middle_mcp_abd", "middle_pip_flex", "middle_dip_flex",
    "ring_mcp_flex", "ring_mcp_abd", "ring_pip_flex", "ring_dip_flex",
    "little_mcp_flex", "little_mcp_abd", "little_pip_flex", "little_dip_flex",
    "thumb_mcp_abd",
)
OPTIONAL_ANGLE = "thumb_mcp_abd"  # absent from a pose means 0 (render/hand/pose_io.h)

FINGER_NAMES = ("thumb", "index", "middle", "ring", "little")


def frame_id(index):
    """The zero-padded id of a global frame index, as in file names: 42 -> "00000042"."""
    return f"{index:08d}"
