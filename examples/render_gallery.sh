#!/usr/bin/env bash
# Render one model in several styles into docs/gallery/NAME.png, printing each command.
#
# Usage, from the repository root:
#     examples/render_gallery.sh [SCENE.json] [OUTDIR]
# SCENE defaults to /work/ref/scenes/mech.json (pass "" for linework's built-in demo scene);
# OUTDIR defaults to docs/gallery. Set LINEWORK to choose the linework executable.
set -euo pipefail

scene="${1-/work/ref/scenes/mech.json}"
out="${2:-docs/gallery}"
linework="${LINEWORK:-linework}"
mkdir -p "$out"

render() {
    local name="$1"
    shift
    local cmd=("$linework" render)
    if [[ -n "$scene" ]]; then
        cmd+=("$scene")
    fi
    cmd+=("$@" -o "$out/$name.png")
    echo "+ ${cmd[*]}"
    "${cmd[@]}"
}

render japanese_brush -s styles/issue6_japanese_brush.py
render pencil_construction -s styles/issue6_pencil_construction.py
render technical -s styles/issue6_technical_hidden.py -s styles/issue6_technical_silhouettes.py
render rope_outline -s styles/skeletal_rope_outline.py
render chain_pattern -s styles/skeletal_chain_pattern.py
render fig11_japanese_brush -s styles/fig11_1_big_brush.py -s styles/fig11_2_small_brush.py
render fig14_long_silhouettes -s styles/fig14_6_long_silhouettes.py
