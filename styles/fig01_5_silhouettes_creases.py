"""Fig. 1, layer 5 of 5: the emphasised parts' visible silhouettes in black, creases in white.

Grabli et al. (2004), Fig. 1: "standard technical illustration conventions are used to draw
creases in white and silhouettes in black". A white line shows only over something darker,
so this module draws each visible crease of the block and the pulley twice: first a thick
black backing stroke, then a thin white stroke over it (a white line bordered in black, as
an engraver would cut it). The visible silhouettes come last, in black, over both.
``Operators.reset(False)`` starts each pass afresh from the whole view map while keeping the
strokes already made, so the one layer holds the three passes in drawing order.

Render the whole figure: see ``fig01_1_construction_lines.py``::

    linework render /tmp/lw_scenes/engine.json -s styles/fig01_1_construction_lines.py \
        -s styles/fig01_2_rest_simplified.py -s styles/fig01_3_hidden_by_others.py \
        -s styles/fig01_4_self_occluded_dashed.py -s styles/fig01_5_silhouettes_creases.py \
        -o docs/figures/fig01_engine.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    ObjectNamesUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
    pyNatureUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    TipRemoverShader,
)
from freestyle.types import Nature, Operators

EMPHASISED = ("block", "pulley")

emphasised_visible = AndUP1D(ObjectNamesUP1D(EMPHASISED), QuantitativeInvisibilityUP1D(0))
silhouette = pyNatureUP1D(Nature.SILHOUETTE | Nature.BORDER)
creases = AndUP1D(AndUP1D(emphasised_visible, pyNatureUP1D(Nature.CREASE)), NotUP1D(silhouette))
silhouettes = AndUP1D(emphasised_visible, silhouette)

# pass 1: black backing under the creases
Operators.select(creases)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(creases))
Operators.create(
    TrueUP1D(),
    [SamplingShader(3), ConstantThicknessShader(5.0), ConstantColorShader(0.0, 0.0, 0.0, 1.0)],
)

# pass 2: the white creases over it, a little shorter so that their ends stay bordered
Operators.reset(False)
Operators.select(creases)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(creases))
Operators.create(
    TrueUP1D(),
    [
        SamplingShader(3),
        TipRemoverShader(2.5),
        ConstantThicknessShader(2.0),
        ConstantColorShader(1.0, 1.0, 1.0, 1.0),
    ],
)

# pass 3: the black silhouettes on top
Operators.reset(False)
Operators.select(silhouettes)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(silhouettes))
Operators.create(
    TrueUP1D(),
    [SamplingShader(3), ConstantThicknessShader(3.0), ConstantColorShader(0.0, 0.0, 0.0, 1.0)],
)
