// glass_caustic.pov: a glass sphere focusing a point light into a caustic on a diffuse floor
// (refraction photons: light -> glass -> glass -> floor, plus a few reflected off the glass or
// inside it). The glass collects no photons itself, so all land on the floor.
// No exact truth: the directions come from two refractions; this map is for realistic
// statistics and for load_file renders.
// Render: povray +Iglass_caustic.pov +W64 +H48 -D (writes glass_caustic.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "glass_caustic.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end
// For the patched POV-Ray (tools/povray/): DirectionCode = "fs264" stores the directions with
// that direction_code, ExactFile = "NAME.exact" saves the exact directions too (save_exact),
// LoadExact = "NAME.exact" renders a loaded map with them (load_exact, tools/render_impact.sh).

global_settings {
  assumed_gamma 1.0
  photons {
    count 30000 #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (DirectionCode) direction_code DirectionCode #end
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <0, 3, -4> look_at <0, 0.6, 0> }
light_source { <2.5, 5, -1.5> color rgb 1 photons { reflection on refraction on } }
sphere {
  <0, 1.3, 0>, 0.8
  pigment { rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0 specular 0.6 roughness 0.005 reflection { 0.05 } }
  interior { ior 1.5 }
  photons { target refraction on reflection on collect off }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
