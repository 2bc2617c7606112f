"""Causal density: how much of the picture the strokes drawn so far cover, near a point.

Grabli et al. (2004, §4.2) call *causal* the density of the drawing being made, as opposed to
the *a priori* density of the view map: a style module can omit a line where earlier lines
already darken the picture. :class:`CausalDensity` keeps a coverage image of the committed
strokes (antialiased with skia, each visible run of a stroke drawn as a polyline of its
thickness; coverage is the alpha channel, so a half-transparent stroke covers half) and
answers Gaussian-weighted mean coverage around points.

What counts: :class:`~linework.style.context.StyleContext` commits each style module's
strokes when the module ends (``end_layer``), so, as in Freestyle, a module sees the strokes
of the modules before it and not its own. :meth:`CausalDensity.add` draws one stroke at once,
for a renderer that wants a module's earlier strokes counted too.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter, map_coordinates

from linework.errors import StyleError

# below this many query points a changing drawing is read locally, not blurred whole
LOCAL_QUERIES = 4096


class CausalDensity:
    """Coverage of the strokes drawn so far, and its Gaussian averages.

    Parameters
    ----------
    width, height : int
        Image size in pixels.

    Attributes
    ----------
    coverage : ndarray of shape (height, width), float
        In [0, 1], row 0 at the bottom (Freestyle's y up), pixel (i, j) at ``[j, i]``.
    """

    def __init__(self, width, height):
        self.width, self.height = int(width), int(height)
        if self.width < 1 or self.height < 1:
            raise StyleError(f"causal density needs an image of at least 1x1, got {width}x{height}")
        self._surface = None
        self._coverage = np.zeros((self.height, self.width))
        self._stale = False
        self._blurred = {}

    # --- drawing ------------------------------------------------------------------------

    def _canvas(self):
        import skia

        if self._surface is None:
            self._surface = skia.Surface(self.width, self.height)
            self._surface.getCanvas().clear(skia.ColorTRANSPARENT)
        return self._surface.getCanvas()

    def add(self, stroke):
        """Draw one stroke into the coverage now."""
        self._draw(stroke)
        self._changed()

    def commit(self, strokes):
        """Draw the strokes of a finished style module (called by ``end_layer``)."""
        for s in strokes:
            self._draw(s)
        self._changed()

    def _changed(self):
        self._stale = True
        self._blurred.clear()

    def _draw(self, stroke):
        import skia

        points = np.asarray(stroke.points, float)
        n = len(points)
        if n == 0:
            return
        canvas = self._canvas()
        visible = np.asarray(stroke.visible_array, bool)
        width = np.asarray(stroke.thickness_array, float).sum(axis=1)
        alpha = np.clip(np.asarray(stroke.alpha_array, float), 0.0, 1.0)
        # skia's rows go down; Freestyle's y goes up
        x = points[:, 0]
        y = self.height - points[:, 1]
        for lo, hi in _visible_runs(visible):
            if hi - lo < 2:
                continue  # a lone visible sample draws nothing, as in the renderers
            w, a = width[lo:hi], alpha[lo:hi]
            if np.ptp(w) <= 0.25:
                # one path of the run's mean width
                pieces = [(lo, hi, float(w.mean()), float(a.mean()))]
            else:
                # a varying width: each segment with the mean of its two ends
                pieces = [
                    (k, k + 2, 0.5 * (width[k] + width[k + 1]), 0.5 * (alpha[k] + alpha[k + 1]))
                    for k in range(lo, hi - 1)
                ]
            for p, q, wd, al in pieces:
                if wd <= 0 or al <= 0:
                    continue
                paint = skia.Paint(
                    AntiAlias=True,
                    Style=skia.Paint.kStroke_Style,
                    StrokeWidth=wd,
                    StrokeCap=skia.Paint.kRound_Cap,
                    StrokeJoin=skia.Paint.kRound_Join,
                    Color=skia.Color(0, 0, 0, int(round(al * 255))),
                )
                path = skia.Path()
                path.moveTo(x[p], y[p])
                for k in range(p + 1, q):
                    path.lineTo(x[k], y[k])
                canvas.drawPath(path, paint)

    @property
    def coverage(self):
        if self._stale and self._surface is not None:
            rgba = self._surface.makeImageSnapshot().toarray()
            self._coverage = rgba[::-1, :, 3].astype(np.float64) / 255.0
            self._stale = False
        return self._coverage

    # --- queries ------------------------------------------------------------------------

    def _region(self, x0, y0, x1, y1):
        """Coverage of pixels [x0, x1) x [y0, y1) (rows bottom-up), zero outside the picture.

        Reads only that region from the drawing surface when it has changed.
        """
        h, w = self.height, self.width
        out = np.zeros((y1 - y0, x1 - x0))
        cx0, cy0, cx1, cy1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if cx0 >= cx1 or cy0 >= cy1:
            return out
        if self._stale and self._surface is not None:
            import skia

            # skia's rows go down: Freestyle rows [cy0, cy1) are skia rows [h - cy1, h - cy0)
            rect = skia.IRect.MakeLTRB(cx0, h - cy1, cx1, h - cy0)
            part = self._surface.makeImageSnapshot(rect).toarray()
            block = part[::-1, :, 3].astype(np.float64) / 255.0
        else:
            block = self.coverage[cy0:cy1, cx0:cx1]
        out[cy0 - y0 : cy1 - y0, cx0 - x0 : cx1 - x0] = block
        return out

    def _local_density(self, xs, ys, sigma):
        """Gaussian-weighted coverage around each point, from the pixels within 4 sigma."""
        r = int(np.ceil(4.0 * sigma))
        cx = xs.ravel() - 0.5  # pixel-centre coordinates: pixel j has its centre at j
        cy = ys.ravel() - 0.5
        jx = np.floor(cx).astype(np.int64)
        jy = np.floor(cy).astype(np.int64)
        offsets = np.arange(-r, r + 2)
        gx = jx[:, None] + offsets  # (Q, W) pixel columns around each point
        gy = jy[:, None] + offsets
        norm = sigma * np.sqrt(2.0 * np.pi)  # the whole kernel: outside the picture is empty
        wx = _gaussian(gx - cx[:, None], sigma) / norm
        wy = _gaussian(gy - cy[:, None], sigma) / norm
        x0, x1 = int(gx.min()), int(gx.max()) + 1
        y0, y1 = int(gy.min()), int(gy.max()) + 1
        region = self._region(x0, y0, x1, y1)
        patch = region[(gy - y0)[:, :, None], (gx - x0)[:, None, :]]  # (Q, W, W)
        out = np.einsum("qi,qij,qj->q", wy, patch, wx)
        out = np.clip(out, 0.0, 1.0).reshape(xs.shape)
        return float(out) if out.ndim == 0 else out

    def _smoothed(self, sigma):
        key = round(float(sigma), 6)
        img = self._blurred.get(key)
        if img is None:
            cov = self.coverage
            # outside the picture nothing is drawn: pad with zero coverage
            img = gaussian_filter(cov, key, mode="constant", cval=0.0) if key > 0 else cov
            self._blurred[key] = img
        return img

    def density(self, x, y, sigma=2.0):
        """Gaussian-weighted mean coverage around points.

        Parameters
        ----------
        x, y : float or ndarray
            Freestyle 2D coordinates (pixels, origin bottom left).
        sigma : float
            Standard deviation of the Gaussian window, pixels.

        Returns
        -------
        float or ndarray of the broadcast shape of ``x`` and ``y``, in [0, 1]
        """
        if not (np.isfinite(sigma) and sigma >= 0):
            raise StyleError(f"density sigma must be a non-negative number, got {sigma}")
        xs, ys = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if not (np.all(np.isfinite(xs)) and np.all(np.isfinite(ys))):
            raise StyleError("density query coordinates must be finite")
        key = round(float(sigma), 6)
        if key > 0 and key not in self._blurred and xs.size <= LOCAL_QUERIES:
            # a few points on a drawing that keeps changing (strokes are added one by one):
            # weigh the coverage around each point instead of blurring the whole picture
            return self._local_density(xs, ys, key)
        img = self._smoothed(sigma)
        # bilinear between pixel centres, zero beyond the picture
        coords = np.stack([ys.ravel() - 0.5, xs.ravel() - 0.5])
        out = map_coordinates(img, coords, order=1, mode="constant", cval=0.0)
        out = np.clip(out, 0.0, 1.0).reshape(xs.shape)
        return float(out) if out.ndim == 0 else out


def _gaussian(d, sigma):
    return np.exp(-0.5 * (d / sigma) ** 2)


def _visible_runs(visible):
    """(start, stop) index ranges of consecutive visible samples."""
    v = np.r_[False, visible, False]
    edges = np.flatnonzero(v[1:] != v[:-1])
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))
