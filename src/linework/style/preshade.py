"""The strokes of a one-at-a-time ``Operators.create``, shaded all together beforehand.

A predicate that reads the drawing so far (the causal density) makes ``create`` choose the
chains one at a time, each stroke made and shaded before the next chain is asked about. When
the predicate is a built-in (it leaves the chains and strokes alone) and every shader is a
built-in whose work on a stroke depends on that stroke alone (no random numbers, no deleting,
no error on a finite stroke), each stroke comes out of the shaders the same whenever it is
shaded: so all of them are shaded first, together, and the chosen ones are taken as they come.

"The same" is bit for bit: sampling is :func:`linework.style.batch.resample_every`, the
per-stroke arithmetic done elementwise over the strokes' concatenated arrays. Only the
identities given to new vertices (uids, tokens that are compared, never read) come in
another order.
"""

from __future__ import annotations

from linework.style.batch import resample_every


def _resample_all(shader, strokes):
    resample_every(strokes, shader._sampling)


def _shade_each(shader, strokes):
    for s in strokes:
        shader.shade(s)


def _forms():
    from linework.freestyle import shaders as S

    return {
        S.ConstantThicknessShader: _shade_each,
        S.ConstantColorShader: _shade_each,
        S.SamplingShader: _resample_all,
    }


def shades_alone(shaders):
    """Whether every shader of ``shaders`` is one that :func:`preshade` can run over all the
    strokes beforehand (its own class, not a subclass: a subclass may do anything)."""
    forms = _forms()
    return all(type(s) in forms for s in shaders)


def preshade(ctx, shaders, strokes):
    """Run ``shaders`` (for which :func:`shades_alone` holds) over all ``strokes``, in order,
    as ``create`` would run them on each stroke."""
    from linework.style.operators import _name

    forms = _forms()
    for shader in shaders:
        with ctx.running(f"shader {_name(shader)}"):
            forms[type(shader)](shader, strokes)
