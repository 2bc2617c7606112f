"""Which built-in objects may be evaluated over many items at once.

A built-in predicate, function or shader carries a batch form (``_evaluate_viewedges``,
``_holds``, ``shade_many``) beside its one-item method (``__call__``, ``shade``). A style
module may subclass it and change the one-item method: Blender then calls the subclass's
method, so linework must too, item by item, and must not take the batch form, which knows
only the built-in's rule.
"""

from __future__ import annotations


def batch_form(obj, name, per_item):
    """``obj``'s batch form ``name``, or None where it must not be used.

    Parameters
    ----------
    obj : object
        A predicate, function or shader.
    name : str
        The batch form's attribute (``"_evaluate_viewedges"``, ``"_holds"``,
        ``"shade_many"``).
    per_item : str
        The one-item method the batch form stands for (``"__call__"``, ``"shade"``).

    Returns
    -------
    callable or None
        None when ``obj`` has no such form, or when its class (or a class between it and the
        class that defines the form) defines its own ``per_item``.
    """
    form = getattr(obj, name, None)
    if form is None:
        return None
    cls = type(obj)
    owner = next((c for c in cls.__mro__ if name in c.__dict__), None)
    if owner is None:  # set on the instance itself: the instance's own business
        return form
    return form if getattr(cls, per_item, None) is getattr(owner, per_item, None) else None
