#!/usr/bin/env bash
# Render one picture per medium and per built-in texture of the mark backend into
# docs/media/, on the built-in demo scene, with examples/mark_style.py.
#
#     examples/render_media.sh
#
# Set LINEWORK to choose the program (default: linework).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
LINEWORK="${LINEWORK:-linework}"
mkdir -p docs/media
for medium in opaque humid dry; do
    LINEWORK_MEDIUM=$medium LINEWORK_TEXTURE= "$LINEWORK" render -s examples/mark_style.py \
        --width 480 --height 360 --seed 1 -o "docs/media/medium_$medium.png"
done
for texture in pencil charcoal ink dry_brush felt_pen; do
    LINEWORK_MEDIUM=humid LINEWORK_TEXTURE=$texture "$LINEWORK" render -s examples/mark_style.py \
        --width 480 --height 360 --seed 1 --paper paper -o "docs/media/texture_$texture.png"
done
