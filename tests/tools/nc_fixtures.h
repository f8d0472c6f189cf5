// NetCDF fixtures as CDL text for ncgen (netcdf-bin), shared by the
// importer tests (current_import_test.cpp) and the header check's tests
// (netcdf_header_check_test.cpp).
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace auvplan::cli::test {

inline std::string join(const std::vector<double>& v, const char* sep = ", ") {
  std::ostringstream s;
  s.precision(10);
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? sep : "") << v[i];
  return s.str();
}

// Fixture A: time(2) x depth(3) x lat(4) x lon(5), packed shorts found by
// standard_name. u = (100 lat_i ... ) chosen linear in lon, lat and depth:
// raw u = 1000 + 100 i_lat + 10 i_lon + 1 i_depth (time 0), 0 at time 1;
// u = raw * 0.0005; v = raw_v * 0.002 + 0.1 with raw_v = 5 i_depth.
inline std::string cdl_a(const std::string& u_name = "uo",
                         const std::string& v_dims = "time, depth, lat, lon",
                         const std::string& time_dim = "time = 2") {
  std::vector<double> u;
  std::vector<double> v;
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i) {
          u.push_back(t == 0 ? 1000 + 100 * j + 10 * i + k : 0);
          v.push_back(5 * k);
        }
  return "netcdf a {\ndimensions:\n " + time_dim +
         " ; depth = 3 ; lat = 4 ; lon = 5 ;\n"
         "variables:\n"
         " double time(time) ; time:standard_name = \"time\" ; time:units = \"hours since "
         "2024-01-01\" ;\n"
         " float depth(depth) ; depth:units = \"m\" ; depth:positive = \"down\" ;\n"
         " float lat(lat) ; lat:units = \"degrees_north\" ;\n"
         " float lon(lon) ; lon:units = \"degrees_east\" ;\n"
         " short " +
         u_name + "(time, depth, lat, lon) ; " + u_name +
         ":standard_name = \"eastward_sea_water_velocity\" ; " + u_name +
         ":scale_factor = 0.0005 ; " + u_name +
         ":_FillValue = -32767s ;\n"
         " short vo(" +
         v_dims +
         ") ; vo:standard_name = \"northward_sea_water_velocity\" ;"
         " vo:scale_factor = 0.002 ; vo:add_offset = 0.1 ;\n"
         "data:\n time = 0, 6 ;\n depth = 0, 10, 20 ;\n lat = 10, 10.02, 10.04, 10.06 ;\n"
         " lon = 20, 20.02, 20.04, 20.06, 20.08 ;\n " +
         u_name + " = " + join(u) +
         " ;\n"
         " vo = " +
         join(v) + " ;\n}\n";
}

// Fixture B: HYCOM-style names, no time or depth axis, float with a fill
// block (land) of 3 x 3 points around lat index 2, lon index 3.
inline std::string cdl_b() {
  std::vector<double> u;
  std::vector<double> v;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 7; ++i) {
      const bool land = j >= 1 && j <= 3 && i >= 2 && i <= 4;
      u.push_back(land ? -999.0 : 0.1 * i);
      v.push_back(land ? -999.0 : 0.05);
    }
  return "netcdf b {\ndimensions:\n lat = 6 ; lon = 7 ;\nvariables:\n"
         " double lat(lat) ; lat:standard_name = \"latitude\" ;\n"
         " double lon(lon) ; lon:standard_name = \"longitude\" ;\n"
         " float water_u(lat, lon) ; water_u:_FillValue = -999.f ;\n"
         " float water_v(lat, lon) ; water_v:missing_value = -999.f ;\n"
         "data:\n lat = 0, 0.01, 0.02, 0.03, 0.04, 0.05 ;\n"
         " lon = 0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06 ;\n water_u = " +
         join(u) + " ;\n water_v = " + join(v) + " ;\n}\n";
}

}  // namespace auvplan::cli::test
