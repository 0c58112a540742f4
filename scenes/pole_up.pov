// pole_up.pov: pole.pov upside down, for the +Y pole. A point light below ONE horizontal mirror
// (a disc facing -Y at y = 12); the reflected photons fall onto a diffuse floor, and their
// stored directions point back up toward the mirrored light, within about 7 degrees of +Y
// (theta codes 58 to 63), with longitudes all around.
// Truth (pole_up.truth.json): direction at p = normalize(L' - p), L' = light mirrored in y = 12.
// The light is slightly off the mirror's axis so no photon lands exactly on the pole.
// Only the mirror is a photon target; direct photons are not stored.
// Render: povray +Ipole_up.pov +W64 +H48 -D (writes pole_up.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "pole_up.ph"; #end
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
camera { location <4, 9, -6> look_at <0, 0, 0> }
light_source { <-0.11, 4, 0.09> color rgb 1 photons { reflection on refraction off } }
disc {
  <-0.1, 12, 0.05>, -y, 1.0
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
