#!/usr/bin/env python3
"""Writes a generated GEBCO-style elevation grid as CDL text for ncgen
(docs/geo.md, "Bathymetry"): a 1.4 km x 1 km bay at 43.7 N 7.3 E, 0.00005
degree samples, elevation in metres positive up. A coast along the north
with a headland, a seamount, a ridge with a gap, and a nodata patch (a
survey hole). No randomness: the same file every run.

    make_bay_cdl.py > bay.cdl && ncgen -o bay.nc bay.cdl
"""
import math
import sys

LAT0, LON0, STEP = 43.6995, 7.2995, 0.00005
NLAT, NLON = 200, 360


def elevation(lat, lon):
    # metres from the south-west corner
    y = (lat - LAT0) * 111_100.0
    x = (lon - LON0) * 111_100.0 * math.cos(math.radians(LAT0))
    z = -35.0 + 0.03 * y                                   # shoaling to the north
    z += 40.0 * math.exp(-((x - 420.0) ** 2 + (y - 820.0) ** 2) / (2 * 110.0 ** 2))  # headland
    z += 30.0 * math.exp(-((x - 820.0) ** 2 + (y - 450.0) ** 2) / (2 * 70.0 ** 2))   # seamount
    if abs(x - 1100.0) < 30.0 and not 380.0 < y < 470.0:  # ridge with a gap
        z += 28.0
    if y > 930.0:                                          # the coast
        z = 4.0 + 0.05 * (y - 930.0)
    if (x - 250.0) ** 2 + (y - 250.0) ** 2 < 40.0 ** 2:   # survey hole
        return None
    return round(z, 1)


def main():
    out = sys.stdout
    out.write("netcdf bay {\ndimensions:\n lat = %d ; lon = %d ;\nvariables:\n" % (NLAT, NLON))
    out.write(' double lat(lat) ; lat:units = "degrees_north" ; lat:standard_name = "latitude" ;\n')
    out.write(' double lon(lon) ; lon:units = "degrees_east" ; lon:standard_name = "longitude" ;\n')
    out.write(' float elevation(lat, lon) ; elevation:units = "m" ;'
              ' elevation:_FillValue = -32767.f ;\n')
    out.write("data:\n lat = %s ;\n" % ", ".join("%.6f" % (LAT0 + j * STEP) for j in range(NLAT)))
    out.write(" lon = %s ;\n" % ", ".join("%.6f" % (LON0 + i * STEP) for i in range(NLON)))
    vals = []
    for j in range(NLAT):
        for i in range(NLON):
            z = elevation(LAT0 + j * STEP, LON0 + i * STEP)
            vals.append("_" if z is None else "%.1f" % z)
    out.write(" elevation = %s ;\n}\n" % ", ".join(vals))


if __name__ == "__main__":
    main()
