"""Ground heights from a DEM (a GeoTIFF or any raster GDAL reads), for `--dem FILE`.

A building stands at the lowest ground point of its footprint: the lowest of the raster
interpolated bilinearly along the outline (every vertex, and every half pixel between) and
of the cells whose centres lie inside. On a plane the outline's lowest vertex is exact, so a
sloping street gives the downhill corner, as a surveyor seats a house.
"""

import numpy as np
import shapely

from .crs import vertical_of


class DemError(ValueError):
    """A DEM that cannot be read or used."""


class Dem:
    def __init__(self, path):
        try:
            import rasterio
        except ImportError:
            raise DemError("--dem needs rasterio (pip install rasterio)") from None
        try:
            self.ds = rasterio.open(path)
        except Exception as e:  # rasterio.errors.RasterioIOError and GDAL's own
            raise DemError(f"cannot read the DEM {path}: {e}") from None
        if self.ds.crs is None:
            self.ds.close()
            raise DemError(f"the DEM {path} states no CRS")
        from pyproj import CRS

        self.path = path
        self.crs = CRS.from_wkt(self.ds.crs.to_wkt())
        self.vertical_crs = vertical_of(self.crs.to_wkt())
        self.nodata = self.ds.nodata
        self.inverse = ~self.ds.transform
        self.step = min(abs(self.ds.transform.a), abs(self.ds.transform.e))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.ds.close()

    def seat(self, specs, frame, report):
        """Give each spec (local metres in `frame`) the DEM's lowest ground under it."""
        from pyproj import Transformer

        to_dem = None
        if not frame.target.equals(self.crs):
            to_dem = Transformer.from_crs(frame.target, self.crs, always_xy=True)
        for spec in specs:
            geom = shapely.from_wkt(spec.footprint_wkt) if spec.footprint_wkt else None
            if geom is None or geom.is_empty:
                continue
            geom = shapely.transform(geom, lambda xy: frame.to_projected(xy))
            if to_dem is not None:
                geom = shapely.transform(
                    geom.segmentize(self.step * 4),
                    lambda xy: np.column_stack(to_dem.transform(*xy.T)),
                )
            z = self.lowest(geom)
            entry = report.entry(spec.id)
            if z is None:
                if entry is not None:
                    entry.warnings.append(f"outside the DEM {self.path} (or on its no-data cells)")
                continue
            spec.ground_z, spec.ground_source = z, "DEM"

    def lowest(self, geom):
        """The lowest ground (m) of a polygon in the DEM's CRS, or None off the raster."""
        from rasterio.windows import Window

        x0, y0, x1, y1 = geom.bounds
        cols, rows = self.inverse * np.array([[x0, x1, x0, x1], [y0, y0, y1, y1]])
        c0 = max(int(np.floor(cols.min())) - 2, 0)
        r0 = max(int(np.floor(rows.min())) - 2, 0)
        c1 = min(int(np.ceil(cols.max())) + 2, self.ds.width)
        r1 = min(int(np.ceil(rows.max())) + 2, self.ds.height)
        if c1 <= c0 or r1 <= r0:
            return None
        band = self.ds.read(1, window=Window(c0, r0, c1 - c0, r1 - r0), masked=True)
        grid = np.ma.filled(band.astype(float), np.nan)
        if self.nodata is not None:
            grid[grid == self.nodata] = np.nan
        samples = [self._along(geom.boundary, grid, c0, r0), self._inside(geom, grid, c0, r0)]
        samples = np.concatenate(samples)
        samples = samples[np.isfinite(samples)]
        return float(samples.min()) if len(samples) else None

    def _along(self, boundary, grid, c0, r0):
        pts = shapely.get_coordinates(boundary.segmentize(self.step / 2))
        cols, rows = self.inverse * pts.T
        # pixel centres sit at (i + 0.5): bilinear between the four around each point
        fc, fr = cols - c0 - 0.5, rows - r0 - 0.5
        i, j = np.floor(fc).astype(int), np.floor(fr).astype(int)
        tc, tr = fc - i, fr - j
        h, w = grid.shape
        out = np.full(len(pts), np.nan)
        ok = (i >= 0) & (j >= 0) & (i + 1 < w) & (j + 1 < h)
        i, j, tc, tr = i[ok], j[ok], tc[ok], tr[ok]
        z = (
            grid[j, i] * (1 - tc) * (1 - tr)
            + grid[j, i + 1] * tc * (1 - tr)
            + grid[j + 1, i] * (1 - tc) * tr
            + grid[j + 1, i + 1] * tc * tr
        )
        out[ok] = z
        return out

    def _inside(self, geom, grid, c0, r0):
        h, w = grid.shape
        jj, ii = np.mgrid[0:h, 0:w]
        t = self.ds.transform
        x, y = t * (ii.ravel() + c0 + 0.5, jj.ravel() + r0 + 0.5)
        inside = shapely.contains_xy(geom, x, y)
        return grid.ravel()[inside]
