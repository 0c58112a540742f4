// grazing.pov: a point light low over a diffuse floor, next to ONE nearly vertical mirror (a disc
// facing +X). Photons reflected downward reach the floor at grazing angles, most of them far
// out: stored directions lie just above the equator (theta codes 0 to 13, a tenth of them in code 0, under 1.4 degrees), point back
// toward -X and spread over about 110 degrees of longitude across the -X seam (phi codes +-126).
// Truth (grazing.truth.json): direction at p = normalize(L' - p), L' = light mirrored in the
// mirror's plane. Only the mirror is a photon target; direct photons are not stored.
// Render: povray +Igrazing.pov +W64 +H48 -D (writes grazing.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "grazing.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end

global_settings {
  assumed_gamma 1.0
  photons {
    count 45000 #if (LoadMap) load_file #else save_file #end MapFile
    // For the patched POV-Ray (tools/povray/, tools/render_impact.sh): ExactFile saves the exact
    // directions (save_exact), LoadExact renders a loaded map with them (load_exact).
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <6, 2, -3> look_at <0, 0.5, 0> }
light_source { <0.5, 0.25, 0.2> color rgb 1 photons { reflection on refraction off } }
disc {
  <0, 1.55, 0>, <1, 0.03, 0.25>, 1.5
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
