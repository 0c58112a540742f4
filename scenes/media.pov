// media.pov: photons through scattering media, so BOTH sections of the map are filled. A glass
// sphere (the photon target) sits inside a hollow box of scattering media that lets photons
// pass through; refracted photons are stored along their path in the media (media photons,
// at most `media 10` per path) and where they land on the floor (surface photons).
// No exact truth; this map is for the media section and for load_file renders.
// Render: povray +Imedia.pov +W64 +H48 -D (writes media.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "media.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end
// For the patched POV-Ray (tools/povray/): #declare DirectionCode = "fs264"; before including
// this scene stores the directions with that direction_code, ExactFile = "NAME.exact" saves
// the exact directions too (save_exact). ScatteringType (default 1,
// isotropic, where a media photon's direction plays no part) 3 (murky Mie) makes the media
// gather depend on the stored directions (tests/povray/patched_schemes.sh).
#ifndef (ScatteringType) #declare ScatteringType = 1; #end

global_settings {
  assumed_gamma 1.0
  photons {
    count 2000 media 10 #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (DirectionCode) direction_code DirectionCode #end
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <0, 3, -4.5> look_at <0, 0.8, 0> }
light_source { <2, 5, -1> color rgb 1 photons { reflection on refraction on } }
sphere {
  <0, 1, 0>, 0.8
  pigment { rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0.05 specular 0.6 roughness 0.005 }
  interior { ior 1.5 }
  photons { target refraction on reflection off }
}
box {
  <-2, 0.01, -2>, <2, 3, 2>
  pigment { rgbt 1 }
  hollow
  interior { media { scattering { ScatteringType, 0.3 } } }
  photons { pass_through }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
