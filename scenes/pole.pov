// pole.pov: a point light above ONE horizontal mirror (a disc facing +Y); the reflected photons
// rise to a diffuse ceiling. The stored direction points back toward the mirrored light, below
// the mirror, so every direction lies within about 7 degrees of the -Y pole (theta codes -63
// and down), with longitudes all around.
// Truth (pole.truth.json): direction at p = normalize(L' - p), L' = light mirrored in y = 0.
// The light is slightly off the mirror's axis so no photon lands exactly on the pole (where
// POV-Ray's phi is undefined). Only the mirror is a photon target; direct photons are not stored.
// Render: povray +Ipole.pov +W64 +H48 -D (writes pole.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "pole.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end

global_settings {
  assumed_gamma 1.0
  photons {
    count 12000 #if (LoadMap) load_file #else save_file #end MapFile
    // For the patched POV-Ray (tools/povray/, tools/render_impact.sh): ExactFile saves the exact
    // directions (save_exact), LoadExact renders a loaded map with them (load_exact).
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <4, 3, -6> look_at <0, 12, 0> }
light_source { <0.13, 8, -0.07> color rgb 1 photons { reflection on refraction off } }
disc {
  <0.1, 0, -0.05>, y, 1.0
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
plane { -y, -12 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }  // ceiling at y = 12
