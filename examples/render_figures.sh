#!/usr/bin/env bash
# Render the figures of Grabli et al. (2004) that linework's own style modules (styles/)
# reproduce, into docs/figures/figNN_*.png.
#
#     examples/render_figures.sh [SCENE_DIR]
#
# The example scenes (bars, engine, torus) are written afresh into SCENE_DIR (a temporary
# folder when none is given) by examples/make_scenes.py; the public reference scenes (mech,
# twoballs, bunny, nut) are read from $REF_SCENES (default /work/ref/scenes). Each command
# below is the one in the docstring of the figure's modules, with /tmp/lw_scenes replaced by
# SCENE_DIR. Set LINEWORK and PYTHON to choose the programs (defaults: linework, python3).
# Prints the wall time of every render.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
LINEWORK="${LINEWORK:-linework}"
PYTHON="${PYTHON:-python3}"
REF="${REF_SCENES:-/work/ref/scenes}"
if [[ $# -ge 1 ]]; then
    SCENES="$1"
else
    SCENES="$(mktemp -d)"
    trap 'rm -rf "$SCENES"' EXIT
fi
mkdir -p "$SCENES" docs/figures
"$PYTHON" examples/make_scenes.py "$SCENES"
for scene in mech twoballs bunny nut; do
    if [[ ! -f "$REF/$scene.json" ]]; then
        echo "render_figures.sh: no reference scene $REF/$scene.json (set REF_SCENES)" >&2
        exit 2
    fi
done

S=styles
render() {
    # render OUT SCENE ARGS...: one figure, timed
    local out="$1"
    shift
    local t0 ms
    t0=$(date +%s%N)
    "$LINEWORK" render "$@" -o "docs/figures/$out" > /dev/null
    ms=$((($(date +%s%N) - t0) / 1000000))
    printf '%-34s %4d.%03d s\n' "$out" $((ms / 1000)) $((ms % 1000))
}

render fig01_engine.png "$SCENES/engine.json" -s $S/fig01_1_construction_lines.py \
    -s $S/fig01_2_rest_simplified.py -s $S/fig01_3_hidden_by_others.py \
    -s $S/fig01_4_self_occluded_dashed.py -s $S/fig01_5_silhouettes_creases.py

render fig04_engine.png "$SCENES/engine.json" -s $S/fig04_1_external_contour.py \
    -s $S/fig04_2_sketchy_guiding_lines.py -s $S/fig04_3_smooth_inner_lines.py
render fig05_bunny.png "$REF/bunny.json" -s $S/fig04_1_external_contour.py \
    -s $S/fig04_2_sketchy_guiding_lines.py -s $S/fig04_3_smooth_inner_lines.py
render fig05_mech.png "$REF/mech.json" -s $S/fig04_1_external_contour.py \
    -s $S/fig04_2_sketchy_guiding_lines.py -s $S/fig04_3_smooth_inner_lines.py

render fig07a_per_viewedge.png "$REF/mech.json" -s $S/fig07a_chain_per_viewedge.py
render fig07b_silhouettes.png "$REF/mech.json" -s $S/fig07b_chain_silhouettes.py
render fig07c_across_natures.png "$REF/mech.json" -s $S/fig07c_chain_across_natures.py

render fig08_strokes_per_chain.png "$SCENES/engine.json" -s $S/fig08_strokes_per_chain.py

render fig09_bars.png "$SCENES/bars.json" -s $S/fig09_1_torus_behind.py \
    -s $S/fig09_2_grid_causal_density.py

render fig10_diffusion.png "$REF/nut.json" -s $S/fig10_1_contour_rippled.py \
    -s $S/fig10_2_anisotropic_diffusion.py

render fig11_japanese_brush.png "$REF/bunny.json" -s $S/fig11_1_big_brush.py \
    -s $S/fig11_2_small_brush.py

render fig12_parameterizations.png "$REF/twoballs.json" -s $S/fig12_1_whole_chain.py \
    -s $S/fig12_2_per_viewedge.py

render fig13_depth_chaining.png "$SCENES/engine.json" -s $S/fig13_chaining_by_depth.py

render fig14_eight_modules.png "$REF/bunny.json" --suggestive \
    -s $S/fig14_1_blueprint_ellipses.py -s $S/fig14_2_blueprint_squares.py \
    -s $S/fig14_3_construction_lines.py -s $S/fig14_4_short_dense_silhouettes.py \
    -s $S/fig14_5_short_suggestive.py -s $S/fig14_6_long_silhouettes.py \
    -s $S/fig14_7_long_external_contour.py -s $S/fig14_8_long_hidden_hints.py
