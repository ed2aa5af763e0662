# Sourced by every script here: sets `hf`, the handforge binary: $HANDFORGE if set, else this
# checkout's build/release/handforge, else handforge on PATH.
hf=${HANDFORGE:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/release/handforge}
[ -x "$hf" ] || hf=handforge
