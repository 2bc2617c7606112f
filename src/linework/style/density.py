"""Causal density: how much ink the strokes drawn so far put near a point.

Grabli et al. (2004, §4.2) call *causal* the density of the drawing being made, as opposed to
the *a priori* density of the view map: a style module can omit a line where earlier lines
already darken the picture. :class:`CausalDensity` draws the strokes with the mark renderer
itself (:func:`linework.marks.raster.draw_drawing`, on its inverted page), so what is counted
is what is drawn: width, caps, medium, texture, colour and alpha. Coverage is the ink at each
pixel in [0, 1]; queries answer its Gaussian-weighted mean around points.

What counts: the drawing so far. :class:`~linework.style.context.StyleContext` adds each
stroke as ``Operators.create`` finishes it (``stroke_made``), so later strokes of the same
module see it, and commits the rest of a module's strokes when the module ends.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import as_strided
from scipy.ndimage import gaussian_filter, map_coordinates

from linework.errors import StyleError

# np.einsum and np.clip as their wrappers call them (a few microseconds less a call: the
# density is asked once per chain)
_einsum = getattr(getattr(np, "_core", None), "multiarray", None)
_einsum = getattr(_einsum, "c_einsum", np.einsum)
_clip = getattr(getattr(getattr(np, "_core", None), "umath", None), "clip", np.clip)

# below this many query points a changing drawing is read locally, not blurred whole
LOCAL_QUERIES = 4096
# tiles of this many pixels square tell where the coverage may be nonzero; a query of more
# than SKIP_WORK window pixels in all reads only the windows that meet an inked tile (the
# others hold zeros: their density is 0 exactly)
TILE = 16
SKIP_WORK = 20_000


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
        # the surface's ink, read back where each stroke was drawn (a stroke's bounds are
        # small, queries are many: reading the surface per query would cost more)
        self._coverage = np.zeros((self.height, self.width))
        self._blurred = {}
        self._pending = []  # (mark, its pixel bounds, its draw commands) not yet drawn
        self._expected = {}  # id(stroke) -> (stroke, mark, draw commands), see expect()
        # the coverage changes only where strokes are read back: its version, and the last
        # local query with the version it read (a predicate often asks twice at the same
        # points, the mean and the maximum of one density)
        self._version = 0
        self._last_query = None
        self._windows = {}  # window size -> strided (W, W) windows of the coverage
        # which tiles hold a nonzero pixel, and their summed-area table (None: to be made)
        self._inked = np.zeros((-(-self.height // TILE), -(-self.width // TILE)), bool)
        self._inked_sums = None

    # --- drawing ------------------------------------------------------------------------

    def _canvas(self):
        import skia

        if self._surface is None:
            self._surface = skia.Surface(self.width, self.height)
            # the mark renderer's inverted page: black is no ink, white is full ink
            self._surface.getCanvas().clear(skia.ColorBLACK)
        return self._surface.getCanvas()

    def add(self, stroke):
        """Count one stroke from now on."""
        self._pending_add(stroke)

    def expect(self, strokes):
        """Strokes that may be added soon, as they are now (and will be when added): their
        snapshots and draw commands are made for all of them at once (the mark renderer's own,
        :func:`linework.marks.raster.prepare_strokes`), instead of one or two at a time when
        a query draws them. ``create`` with the built-in density predicate and shaders shades
        every stroke first, then adds the chosen ones. An empty list forgets them.
        """
        from linework.marks.drawing import strokes_to_drawings
        from linework.marks.raster import prepare_strokes

        self._expected = {}
        if not strokes:
            return
        marks = strokes_to_drawings(strokes, "causal density")
        ready = [k for k, m in enumerate(marks) if m is not None]
        if not ready:
            return
        commands = prepare_strokes([marks[k] for k in ready], self.width, self.height)
        boxes = _many_bounds([marks[k] for k in ready], self.width, self.height)
        for k, command, box in zip(ready, commands, boxes, strict=True):
            self._expected[id(strokes[k])] = (strokes[k], marks[k], command, box)

    def commit(self, strokes):
        """Count the strokes of a finished style module (called by ``end_layer``)."""
        for s in strokes:
            self._pending_add(s)

    # Strokes are drawn when a query needs them, not when they are added: a style module
    # alternates queries and additions, and a query far from the strokes added since the
    # last drawing need not wait for them. The pending strokes are drawn all together, in
    # the order they came, as soon as a query reads pixels that one of them may ink (the
    # media blend in order, so never a later stroke before an earlier one).

    def _pending_add(self, stroke):
        from linework.marks.drawing import stroke_to_drawing

        if len(stroke) == 0:
            return
        ready = self._expected.pop(id(stroke), None)
        if ready is not None and ready[0] is stroke:  # its snapshot made already
            self._pending.append((ready[1], ready[3], ready[2]))
            return
        mark = stroke if hasattr(stroke, "points") and not hasattr(stroke, "_arr") else None
        if mark is None:  # a snapshot: what the stroke is now is what is counted
            mark = stroke_to_drawing(stroke, "causal density")
        self._pending.append((mark, _bounds(mark, self.width, self.height), None))

    def _flush(self, region=None):
        """Draw the pending strokes if one of them may ink ``region`` (x0, y0, x1, y1;
        None: anywhere)."""
        if not self._pending:
            return
        if region is not None:
            x0, y0, x1, y1 = region
            if not any(b[0] < x1 and x0 < b[2] and b[1] < y1 and y0 < b[3]
                       for _, b, _ in self._pending):  # fmt: skip
                return
        self._draw([(m, c) for m, _, c in self._pending])
        boxes = np.array([b for _, b, _ in self._pending], np.int64)
        self._pending = []
        union = (*boxes[:, :2].min(axis=0), *boxes[:, 2:].max(axis=0))
        area = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])
        if area.sum() >= (union[2] - union[0]) * (union[3] - union[1]):
            self._read_back(*union)
        else:  # a few small strokes far apart: read each one's pixels
            for box in boxes.tolist():
                self._read_back(*box)

    def _read_back(self, x0, y0, x1, y1):
        """Copy the ink of pixels [x0, x1) x [y0, y1) (Freestyle rows, bottom-up) from the
        drawing surface into :attr:`coverage`."""
        import skia

        h = self.height
        x0, y0 = max(int(x0), 0), max(int(y0), 0)
        x1, y1 = min(int(x1), self.width), min(int(y1), h)
        self._blurred.clear()
        if x0 >= x1 or y0 >= y1:
            return
        self._version += 1
        # skia's rows go down: Freestyle rows [y0, y1) are skia rows [h - y1, h - y0)
        px = np.empty((y1 - y0, x1 - x0, 4), np.uint8)
        info = skia.ImageInfo.MakeN32Premul(x1 - x0, y1 - y0)
        if not self._surface.readPixels(info, px, 4 * (x1 - x0), x0, h - y1):
            px = self._surface.makeImageSnapshot(  # pragma: no cover - readPixels works
                skia.IRect.MakeLTRB(x0, h - y1, x1, h - y0)).toarray()  # fmt: skip
        # ink on the inverted page: the mean of the colour channels (their sum, exact in
        # integers, over 3: what a float mean gives, a fifth of the time)
        px = px[::-1]
        total = px[..., 0].astype(np.uint16)
        total += px[..., 1]
        total += px[..., 2]
        self._coverage[y0:y1, x0:x1] = total / 3.0 / 255.0
        # the tiles these pixels lie in, read again from the coverage
        ty0, tx0 = y0 // TILE, x0 // TILE
        ty1, tx1 = -(-y1 // TILE), -(-x1 // TILE)
        block = self._coverage[ty0 * TILE : ty1 * TILE, tx0 * TILE : tx1 * TILE] != 0
        rows = np.logical_or.reduceat(block, np.arange(0, block.shape[0], TILE), axis=0)
        self._inked[ty0:ty1, tx0:tx1] = np.logical_or.reduceat(
            rows, np.arange(0, block.shape[1], TILE), axis=1)  # fmt: skip
        self._inked_sums = None

    def _draw(self, marks):
        """Draw marks with the mark renderer itself, so what is counted is what is drawn
        (their width, caps, medium, texture and colour: a light mark counts for little).

        ``marks``: (DrawingStroke, draw commands or None) in order; the commands made for it
        already (:meth:`expect`) are drawn as they are, the others by ``draw_drawing``.
        """
        from linework.marks.drawing import Drawing, DrawingLayer
        from linework.marks.raster import draw_drawing, draw_prepared

        canvas = self._canvas()
        run = []  # marks without commands, drawn together

        def draw_run():
            if run:
                batch = Drawing(self.width, self.height, [DrawingLayer("density", run)])
                draw_drawing(canvas, batch, 1.0, inverted=True)
                run.clear()

        for mark, command in marks:
            if command is None:
                run.append(mark)
                continue
            draw_run()
            draw_prepared(canvas, [command])
        draw_run()

    @property
    def coverage(self):
        self._flush()
        return self._coverage

    # --- queries ------------------------------------------------------------------------

    def _region(self, x0, y0, x1, y1, flush=True):
        """Coverage of pixels [x0, x1) x [y0, y1) (rows bottom-up), zero outside the picture
        (a view of :attr:`coverage` when it lies inside: not to be written).

        Reads only that region from the drawing surface when it has changed (``flush``:
        unless the caller has just drawn what may ink it).
        """
        if flush:
            self._flush((x0, y0, x1, y1))
        h, w = self.height, self.width
        if x0 >= 0 and y0 >= 0 and x1 <= w and y1 <= h:
            return self._coverage[y0:y1, x0:x1]  # inside the picture: the pixels themselves
        out = np.zeros((y1 - y0, x1 - x0))
        cx0, cy0, cx1, cy1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if cx0 >= cx1 or cy0 >= cy1:
            return out
        out[cy0 - y0 : cy1 - y0, cx0 - x0 : cx1 - x0] = self._coverage[cy0:cy1, cx0:cx1]
        return out

    def _inked_windows(self, iy, ix, w):
        """Whether the (w, w) window with first row ``iy`` and column ``ix`` (each ndarray of
        shape (Q,)) meets a tile that holds ink; False means all its pixels are 0."""
        sums = self._inked_sums
        if sums is None:
            sums = np.zeros((self._inked.shape[0] + 1, self._inked.shape[1] + 1), np.int64)
            np.cumsum(np.cumsum(self._inked, axis=0), axis=1, out=sums[1:, 1:])
            self._inked_sums = sums
        # the window's pixels inside the picture, and the tiles they lie in
        y0, y1 = np.maximum(iy, 0), np.minimum(iy + w, self.height) - 1
        x0, x1 = np.maximum(ix, 0), np.minimum(ix + w, self.width) - 1
        inside = (y0 <= y1) & (x0 <= x1)
        h, w_ = self.height - 1, self.width - 1  # (windows off the picture: any tile)
        ty0, ty1 = np.clip(y0, 0, h) // TILE, np.clip(y1, 0, h) // TILE + 1
        tx0, tx1 = np.clip(x0, 0, w_) // TILE, np.clip(x1, 0, w_) // TILE + 1
        count = sums[ty1, tx1] - sums[ty0, tx1] - sums[ty1, tx0] + sums[ty0, tx0]
        return inside & (count > 0)

    def _window_sums(self, windows, rows, cols, iy, ix, w, weights):
        """The Gaussian-weighted sums of the (w, w) windows ``windows[rows, cols]``
        (unclipped), ndarray of shape (Q,): the window's rows weighed by the column weights,
        then summed by the row weights (a batched product: three times faster than one
        three-operand einsum). ``iy``, ``ix``: the windows' first pixel in the picture;
        ``weights(some)``: the column and row weights (each (len(some), w)) of points
        ``some`` (an index array, or a slice of all).

        A large query reads (and weighs) only the windows that may hold ink: each point's
        sum is computed on its own, the same value whichever points are computed with it.
        """
        if len(rows) * w * w <= SKIP_WORK:
            wx, wy = weights(slice(None))
            patch = windows[rows, cols]  # (Q, W, W)
            return _einsum("qi,qi->q", wy, (patch @ wx[:, :, None])[:, :, 0])
        out = np.zeros(len(rows))
        some = np.flatnonzero(self._inked_windows(iy, ix, w))
        if len(some):
            wx, wy = weights(some)
            patch = windows[rows[some], cols[some]]
            out[some] = _einsum("qi,qi->q", wy, (patch @ wx[:, :, None])[:, :, 0])
        return out

    def _local_density(self, xs, ys, sigma):
        """Gaussian-weighted coverage around each point, from the pixels within 4 sigma."""
        r = int(np.ceil(4.0 * sigma))
        cx = xs.ravel() - 0.5  # pixel-centre coordinates: pixel j has its centre at j
        cy = ys.ravel() - 0.5
        jx = np.floor(cx).astype(np.int64)
        jy = np.floor(cy).astype(np.int64)
        # the pixels the windows read: draw what may ink them, then the same query on the
        # same coverage is the same answer
        x0, x1 = int(jx.min()) - r, int(jx.max()) + r + 2
        y0, y1 = int(jy.min()) - r, int(jy.max()) + r + 2
        self._flush((x0, y0, x1, y1))
        query = (sigma, xs.shape, xs.tobytes(), ys.tobytes())
        last = self._last_query
        if last is not None and last[0] == self._version and last[1] == query:
            return last[2] if np.ndim(last[2]) == 0 else last[2].copy()
        offsets = np.arange(-r, r + 2)
        norm = sigma * np.sqrt(2.0 * np.pi)  # the whole kernel: outside the picture is empty

        def weights(some):
            # (Q, W) pixel columns and rows around each point, and their Gaussian weights
            gx = jx[some, None] + offsets
            gy = jy[some, None] + offsets
            wx = _gaussian(gx - cx[some, None], sigma) / norm
            wy = _gaussian(gy - cy[some, None], sigma) / norm
            return wx, wy

        region = self._region(x0, y0, x1, y1, flush=False)
        # the (W, W) pixels around each point: windows of the region (a copy of rows, not a
        # gather of single pixels; the same values)
        w = len(offsets)
        h0, w0 = region.shape  # at least (w, w): the windows' own rows and columns
        windows = as_strided(region, (h0 - w + 1, w0 - w + 1, w, w), region.strides * 2,
                             writeable=False)  # fmt: skip
        iy, ix = jy - r, jx - r  # (the windows' first rows and columns)
        out = self._window_sums(windows, iy - y0, ix - x0, iy, ix, w, weights)
        out = np.clip(out, 0.0, 1.0).reshape(xs.shape)
        out = float(out) if out.ndim == 0 else out
        self._last_query = (self._version, query, out if np.ndim(out) == 0 else out.copy())
        return out

    def prepared_density(self, queries, k):
        """The density at point set ``k`` of ``queries`` (a :class:`PreparedQueries`): what
        ``density(x_k, y_k, sigma)`` answers, bit for bit, from the pixels and weights
        prepared for all sets at once.

        Returns
        -------
        ndarray of shape (n_k,), in [0, 1]
        """
        lo, hi = queries.starts[k], queries.ends[k]
        iy0, iy1, ix0, ix1 = queries.spans[k]
        w = queries.window
        key = queries.key
        if (key <= 0.0 or key in self._blurred or hi - lo > LOCAL_QUERIES or iy0 < 0
                or ix0 < 0 or iy1 > self.height - w or ix1 > self.width - w):  # fmt: skip
            # not a local query inside the picture (or non-finite points): the general path
            # (which also says what is wrong with the points)
            return np.asarray(self.density(queries.x[lo:hi], queries.y[lo:hi], queries.sigma))
        self._flush(queries.boxes[k])
        windows = self._windows.get(w)
        if windows is None:
            cov = self._coverage  # (updated in place: its windows stay true)
            windows = self._windows[w] = as_strided(
                cov, (self.height - w + 1, self.width - w + 1, w, w), cov.strides * 2,
                writeable=False)  # fmt: skip
        # as _local_density: the (W, W) pixels around each point, weighed
        iy, ix = queries.iy[lo:hi], queries.ix[lo:hi]
        wx, wy = queries.wx[lo:hi], queries.wy[lo:hi]
        out = self._window_sums(windows, iy, ix, iy, ix, w, lambda some: (wx[some], wy[some]))
        return _clip(out, 0.0, 1.0)

    def _smoothed(self, sigma):
        key = round(float(sigma), 6)
        self._flush()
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
        if key in self._blurred:
            self._flush()  # (a blur of the picture before the pending strokes is stale)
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


class PreparedQueries:
    """Local density queries of many point sets, the per-point part made once for all.

    :meth:`CausalDensity.prepared_density` answers set ``k`` as ``density(x_k, y_k, sigma)``
    would, with the pixel of each point, the rows and columns of its window and their
    Gaussian weights computed here, elementwise over all the points (the same operations as
    :meth:`CausalDensity._local_density`, so the same values).

    Parameters
    ----------
    x, y : ndarray of shape (n,)
        The points of all sets, one set after the other (Freestyle coordinates).
    counts : ndarray of shape (m,), int
        Points per set; every set has at least one.
    sigma : float
        Standard deviation of the Gaussian window, pixels (non-negative, finite).

    Attributes
    ----------
    starts, ends : list of int
        Set ``k`` is points ``starts[k]:ends[k]``.
    ix, iy : ndarray of shape (n,), int
        First column and row of each point's window.
    wx, wy : ndarray of shape (n, window)
        The window's column and row weights.
    boxes : list of tuple
        Per set, the pixels (x0, y0, x1, y1) its windows read (what must be drawn first).
    spans : list of tuple
        Per set, (min iy, max iy, min ix, max ix): whether the windows lie in the picture.
    """

    def __init__(self, x, y, counts, sigma):
        self.x = np.asarray(x, float)
        self.y = np.asarray(y, float)
        self.sigma = sigma
        self.key = key = round(float(sigma), 6)
        counts = np.asarray(counts, np.int64)
        ends = np.cumsum(counts)
        self.starts, self.ends = (ends - counts).tolist(), ends.tolist()
        r = int(np.ceil(4.0 * key))
        self.window = 2 * r + 2
        finite = np.isfinite(self.x) & np.isfinite(self.y)
        cx = np.where(finite, self.x, 0.0) - 0.5  # (sets with non-finite points: see below)
        cy = np.where(finite, self.y, 0.0) - 0.5
        jx = np.floor(cx).astype(np.int64)
        jy = np.floor(cy).astype(np.int64)
        offsets = np.arange(-r, r + 2)
        norm = key * np.sqrt(2.0 * np.pi)
        with np.errstate(divide="ignore", invalid="ignore"):  # (sigma 0: never read)
            self.wx = _gaussian(jx[:, None] + offsets - cx[:, None], key) / norm
            self.wy = _gaussian(jy[:, None] + offsets - cy[:, None], key) / norm
        self.ix, self.iy = jx - r, jy - r
        if len(counts) == 0:
            self.boxes, self.spans = [], []
            return
        at = ends - counts
        lo_x, hi_x = np.minimum.reduceat(jx, at), np.maximum.reduceat(jx, at)
        lo_y, hi_y = np.minimum.reduceat(jy, at), np.maximum.reduceat(jy, at)
        self.boxes = list(zip((lo_x - r).tolist(), (lo_y - r).tolist(), (hi_x + r + 2).tolist(),
                              (hi_y + r + 2).tolist(), strict=True))  # fmt: skip
        # a set with a non-finite point is sent to the general path (which rejects it)
        bad = np.add.reduceat((~finite).astype(np.int64), at) > 0
        lo_y = np.where(bad, -1, lo_y - r)
        self.spans = list(zip(lo_y.tolist(), (hi_y - r).tolist(), (lo_x - r).tolist(),
                              (hi_x - r).tolist(), strict=True))  # fmt: skip


def _bounds(mark, width, height):
    """Pixels (x0, y0, x1, y1), Freestyle rows, that drawing ``mark`` may have inked: its
    backbone's box grown by its widest thickness (caps included) and antialiasing. The whole
    page for a skeletal mark, whose picture may reach past the thickness."""
    if mark.mark is not None:
        return 0, 0, width, height
    pts = np.asarray(mark.points, float)
    reach = float(np.max(np.sum(mark.thickness, axis=1), initial=0.0)) + 3.0
    lo = np.floor(pts.min(axis=0) - reach)
    hi = np.ceil(pts.max(axis=0) + reach)
    return int(lo[0]), int(lo[1]), int(hi[0]) + 1, int(hi[1]) + 1


def _many_bounds(marks, width, height):
    """:func:`_bounds` of many marks (each with points) at once: the same numbers."""
    counts = np.array([len(m.points) for m in marks], np.int64)
    at = np.cumsum(counts) - counts
    pts = np.concatenate([np.asarray(m.points, float) for m in marks])
    width_at = np.sum(np.concatenate([m.thickness for m in marks]), axis=1)
    reach = np.maximum(np.maximum.reduceat(width_at, at), 0.0) + 3.0  # (max(..., initial=0))
    lo = np.floor(np.minimum.reduceat(pts, at) - reach[:, None]).astype(np.int64)
    hi = np.ceil(np.maximum.reduceat(pts, at) + reach[:, None]).astype(np.int64) + 1
    boxes = list(zip(lo[:, 0].tolist(), lo[:, 1].tolist(), hi[:, 0].tolist(), hi[:, 1].tolist(),
                     strict=True))  # fmt: skip
    return [(0, 0, width, height) if m.mark is not None else box
            for m, box in zip(marks, boxes, strict=True)]  # fmt: skip


def _gaussian(d, sigma):
    return np.exp(-0.5 * (d / sigma) ** 2)
