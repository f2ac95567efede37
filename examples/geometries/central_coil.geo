// A damper with one central coil in a groove of the outer ring (mm). Its flux leaves the outer
// ring through the left pole face, crosses the film, runs axially along the inner ring and
// crosses the film again, back into the right pole face: the film is crossed twice in series.
// x is axial, y radial; the inner assembly is displaced by eccentricity_mm along +y.
// Roles of the groups: examples/geometries/central_coil.toml.
SetFactory("OpenCASCADE");

DefineConstant[ eccentricity_mm = {0, Name "Parameters/eccentricity_mm"} ];
DefineConstant[ pole_width_mm = {14, Name "Parameters/pole_width_mm"} ];
e = eccentricity_mm; wp = pole_width_mm;
shaft_r = 15; sleeve_r = 20; bearing_r = 30; ring_r = 35; c = 2.5;
coil_w = 12; bobbin = 1; coil_h = 240 / 1.76e6 * 1e6 / coil_w; yoke = 12; margin = 60;
half_l = coil_w / 2 + wp;                      // half length of the film and the rings
bore = ring_r + c; coil_lo = bore + bobbin; coil_hi = coil_lo + coil_h; top = coil_hi + yoke;
box_x = half_l + margin; box_y = top + margin;

Macro MakeRect
  last = news;
  Rectangle(last) = {Min(x0, x1), Min(y0, y1), 0, Fabs(x1 - x0), Fabs(y1 - y0)};
Return

Macro Add
  Call MakeRect;
  If (g == 1) steel_moving[] += {last}; EndIf
  If (g == 2) sleeve[] += {last}; EndIf
  If (g == 3) outer_ring[] += {last}; EndIf
  If (g == 4) bobbin_ring[] += {last}; EndIf
  If (g == 5) film_top_left[] += {last}; EndIf
  If (g == 6) film_top_right[] += {last}; EndIf
  If (g == 7) film_bottom_left[] += {last}; EndIf
  If (g == 8) film_bottom_right[] += {last}; EndIf
  If (g == 9) film_under_coil[] += {last}; EndIf
  If (g == 10) coil_top[] += {last}; EndIf
  If (g == 11) coil_bottom[] += {last}; EndIf
Return

steel_moving[] = {}; sleeve[] = {}; outer_ring[] = {}; bobbin_ring[] = {};
film_top_left[] = {}; film_top_right[] = {}; film_bottom_left[] = {}; film_bottom_right[] = {};
film_under_coil[] = {}; coil_top[] = {}; coil_bottom[] = {};

g = 1; x0 = -box_x; x1 = box_x; y0 = -shaft_r + e; y1 = shaft_r + e; Call Add;  // shaft
For k In {0:1}
  side = 1 - 2 * k;
  g = 2; x0 = -half_l; x1 = half_l; y0 = side * shaft_r + e; y1 = side * sleeve_r + e; Call Add;
  g = 1; y0 = side * sleeve_r + e; y1 = side * ring_r + e; Call Add;     // bearing + inner ring
  // film: two pole faces and the part under the coil (its inner face moves with the ring)
  y0 = side * ring_r + e; y1 = side * bore;
  g = (side > 0) ? 5 : 7; x0 = -half_l; x1 = -coil_w / 2; Call Add;
  g = 9; x0 = -coil_w / 2; x1 = coil_w / 2; Call Add;
  g = (side > 0) ? 6 : 8; x0 = coil_w / 2; x1 = half_l; Call Add;
  // outer ring: two poles, the yoke over the coil; the coil on a non-magnetic bobbin
  g = 3; x0 = -half_l; x1 = -coil_w / 2; y0 = side * bore; y1 = side * top; Call Add;
  x0 = coil_w / 2; x1 = half_l; Call Add;
  x0 = -coil_w / 2; x1 = coil_w / 2; y0 = side * coil_hi; y1 = side * top; Call Add;
  g = 4; y0 = side * bore; y1 = side * coil_lo; Call Add;
  g = (side > 0) ? 10 : 11; y0 = side * coil_lo; y1 = side * coil_hi; Call Add;
EndFor

parts[] = {steel_moving[], sleeve[], outer_ring[], bobbin_ring[], film_top_left[],
           film_top_right[], film_bottom_left[], film_bottom_right[], film_under_coil[],
           coil_top[], coil_bottom[]};
outer = news;
Rectangle(outer) = {-box_x, -box_y, 0, 2 * box_x, 2 * box_y};
air[] = BooleanDifference{ Surface{outer}; Delete; }{ Surface{parts[]}; };
BooleanFragments{ Surface{parts[], air[]}; Delete; }{}

Physical Surface("inner_steel") = {steel_moving[]};
Physical Surface("sleeve") = {sleeve[]};
Physical Surface("outer_ring") = {outer_ring[]};
Physical Surface("bobbin") = {bobbin_ring[]};
Physical Surface("film_top_left") = {film_top_left[]};
Physical Surface("film_top_right") = {film_top_right[]};
Physical Surface("film_bottom_left") = {film_bottom_left[]};
Physical Surface("film_bottom_right") = {film_bottom_right[]};
Physical Surface("film_under_coil") = {film_under_coil[]};
Physical Surface("coil_top") = {coil_top[]};
Physical Surface("coil_bottom") = {coil_bottom[]};
Physical Surface("air") = {air[]};
