"""Fig. 9, layer 1 of 2: the torus behind the grid, in continuous strokes.

Grabli et al. (2004), §4 and Fig. 9: "the compressor behind the grid also uses an advanced
chaining iterator to avoid the dashed line effect". The bars in front cut the torus's lines
into many short visible pieces; ``pyFillOcclusionsRelativeChainingIterator(0.3)`` chains
across the hidden stretches that are shorter than 30 % of the chain, so that each line of
the torus stays one stroke. Drawn first, in a mid grey; the grid (layer 2) comes on top.

Render (from the repository root, after ``python examples/make_scenes.py /tmp/lw_scenes``)::

    linework render /tmp/lw_scenes/bars.json -s styles/fig09_1_torus_behind.py \
        -s styles/fig09_2_grid_causal_density.py -o docs/figures/fig09_bars.png
"""

from freestyle.chainingiterators import pyFillOcclusionsRelativeChainingIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    ObjectNamesUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
)
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators

torus = ObjectNamesUP1D(("torus",))
Operators.select(AndUP1D(torus, QuantitativeInvisibilityUP1D(0)))
# hidden stretches are outside the selection: the iterator bridges the short ones
Operators.bidirectional_chain(pyFillOcclusionsRelativeChainingIterator(0.3), NotUP1D(torus))
shaders = [
    SamplingShader(3),
    ConstantThicknessShader(2.0),
    ConstantColorShader(0.35, 0.35, 0.4, 1.0),
]
Operators.create(TrueUP1D(), shaders)
