// The built-in damper section (geometry/section.py, DEFAULT_SECTION) drawn in gmsh, in mm.
// x is axial (0 at the middle of the damper), y radial; the inner assembly (shaft, sleeve,
// bearing, inner ring) is displaced by the eccentricity along +y: the top film is c - e thick
// and the bottom one c + e. mrcal sets eccentricity_mm for each position of the sweep.
// Roles of the groups: examples/geometries/paper_section.toml.
SetFactory("OpenCASCADE");

DefineConstant[ eccentricity_mm = {0, Name "Parameters/eccentricity_mm"} ];
DefineConstant[ spring_width_mm = {3, Name "Parameters/spring_width_mm"} ];
e = eccentricity_mm;
shaft_r = 15; sleeve_r = 20; bearing_r = 30; ring_r = 35; c = 2.5;
half_l = 15; half_b = 15; coil_w = 8; ws = spring_width_mm; plate = 5; margin = 60;
coil_h = 240 / 1.76e6 * 1e6 / coil_w;          // coil area turns / (A/m^2 at 1 A), mm^2
half_i = half_l + coil_w + ws;                  // inner ring half length
bore = ring_r + c; coil_top = bore + coil_h; top = coil_top + plate;
box_x = half_i + margin; box_y = top + margin;

// A rectangle x0..x1 by y0..y1 (any order), added to the list s[] of group g.
Macro MakeRect
  last = news;
  Rectangle(last) = {Min(x0, x1), Min(y0, y1), 0, Fabs(x1 - x0), Fabs(y1 - y0)};
Return

Macro Add
  Call MakeRect;
  If (g == 1) shaft[] += {last}; EndIf
  If (g == 2) sleeve[] += {last}; EndIf
  If (g == 3) bearing[] += {last}; EndIf
  If (g == 4) inner_ring[] += {last}; EndIf
  If (g == 5) film_top[] += {last}; EndIf
  If (g == 6) film_bottom[] += {last}; EndIf
  If (g == 7) outer_ring[] += {last}; EndIf
  If (g == 8) casing[] += {last}; EndIf
  If (g == 9) spring[] += {last}; EndIf
  If (g == 10) seal[] += {last}; EndIf
  If (g == 11) coil_left_top[] += {last}; EndIf
  If (g == 12) coil_right_top[] += {last}; EndIf
  If (g == 13) coil_left_bottom[] += {last}; EndIf
  If (g == 14) coil_right_bottom[] += {last}; EndIf
Return

shaft[] = {}; sleeve[] = {}; bearing[] = {}; inner_ring[] = {}; film_top[] = {};
film_bottom[] = {}; outer_ring[] = {}; casing[] = {}; spring[] = {}; seal[] = {};
coil_left_top[] = {}; coil_right_top[] = {}; coil_left_bottom[] = {}; coil_right_bottom[] = {};

g = 1; x0 = -box_x; x1 = box_x; y0 = -shaft_r + e; y1 = shaft_r + e; Call Add;
For k In {0:1}
  side = 1 - 2 * k;
  // moving parts of this half
  g = 2; x0 = -half_b; x1 = half_b; y0 = side * shaft_r + e; y1 = side * sleeve_r + e; Call Add;
  g = 3; y0 = side * sleeve_r + e; y1 = side * bearing_r + e; Call Add;
  g = 4; x0 = -half_i; x1 = half_i; y0 = side * bearing_r + e; y1 = side * ring_r + e; Call Add;
  // film (moving inner face), outer ring
  g = (side > 0) ? 5 : 6; x0 = -half_l; x1 = half_l; y0 = side * ring_r + e; y1 = side * bore;
  Call Add;
  g = 7; y0 = side * bore; y1 = side * top; Call Add;
  For m In {0:1}
    sx = 2 * m - 1;
    g = 10; x0 = sx * half_l; x1 = sx * (half_l + coil_w); y0 = side * ring_r + e;
    y1 = side * bore; Call Add;
    g = 9; x0 = sx * (half_l + coil_w); x1 = sx * half_i; Call Add;
    If (side > 0)
      g = (sx < 0) ? 11 : 12;
    Else
      g = (sx < 0) ? 13 : 14;
    EndIf
    x0 = sx * half_l; x1 = sx * (half_l + coil_w); y0 = side * bore; y1 = side * coil_top;
    Call Add;
    g = 8; x0 = sx * (half_l + coil_w); x1 = sx * half_i; Call Add;
    x0 = sx * half_l; y0 = side * coil_top; y1 = side * top; Call Add;
  EndFor
EndFor

parts[] = {shaft[], sleeve[], bearing[], inner_ring[], film_top[], film_bottom[], outer_ring[],
           casing[], spring[], seal[], coil_left_top[], coil_right_top[], coil_left_bottom[],
           coil_right_bottom[]};
outer = news;
Rectangle(outer) = {-box_x, -box_y, 0, 2 * box_x, 2 * box_y};
air[] = BooleanDifference{ Surface{outer}; Delete; }{ Surface{parts[]}; };
BooleanFragments{ Surface{parts[], air[]}; Delete; }{}

Physical Surface("shaft") = {shaft[]};
Physical Surface("sleeve") = {sleeve[]};
Physical Surface("bearing") = {bearing[]};
Physical Surface("inner_ring") = {inner_ring[]};
Physical Surface("film_top") = {film_top[]};
Physical Surface("film_bottom") = {film_bottom[]};
Physical Surface("outer_ring") = {outer_ring[]};
Physical Surface("casing") = {casing[]};
Physical Surface("spring") = {spring[]};
Physical Surface("seal") = {seal[]};
Physical Surface("coil_left_top") = {coil_left_top[]};
Physical Surface("coil_right_top") = {coil_right_top[]};
Physical Surface("coil_left_bottom") = {coil_left_bottom[]};
Physical Surface("coil_right_bottom") = {coil_right_bottom[]};
Physical Surface("air") = {air[]};
eps = 1e-6;
Physical Curve("far") = {Curve In BoundingBox{-box_x - eps, -box_y - eps, -eps, box_x + eps, -box_y + eps, eps},
                         Curve In BoundingBox{-box_x - eps, box_y - eps, -eps, box_x + eps, box_y + eps, eps},
                         Curve In BoundingBox{-box_x - eps, -box_y - eps, -eps, -box_x + eps, box_y + eps, eps},
                         Curve In BoundingBox{box_x - eps, -box_y - eps, -eps, box_x + eps, box_y + eps, eps}};
