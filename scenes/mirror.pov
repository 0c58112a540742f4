// mirror.pov: a point light and ONE flat mirror (a disc, so no edges or side faces), photons
// caught by a diffuse floor. Only the mirror is a photon target and the floor stores no direct
// photons, so every stored photon came light -> mirror -> floor.
// Truth (mirror.truth.json): the stored direction of the photon at p is normalize(L' - p),
// L' being the light mirrored in the mirror's plane. Keep the numbers here and there in step.
// Render: povray +Imirror.pov +W64 +H48 -D (writes mirror.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "mirror.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end
// For the patched POV-Ray (tools/povray/): #declare DirectionCode = "fs264"; before including
// this scene stores the directions with that direction_code, ExactFile = "NAME.exact" saves
// the exact directions too (save_exact), LoadExact = "NAME.exact" with LoadMap renders with
// them (load_exact; tools/render_impact.sh); PhotonCount (default 12000) sets
// how many photons are shot (tools/bench_povray.sh). Without DirectionCode the stock povray
// renders the scene as before.
#ifndef (PhotonCount) #declare PhotonCount = 12000; #end

#declare Light = <2.1, 1.4, -1.3>;
#declare MirrorPoint = <-0.2, 3.0, 0.4>;
#declare MirrorNormal = <0.35, -1.0, 0.25>;  // normalised by the disc; the truth file holds it as is

global_settings {
  assumed_gamma 1.0
  photons {
    count PhotonCount #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (DirectionCode) direction_code DirectionCode #end
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <3, 7, -4> look_at <-1.5, 0, 4> }
light_source { Light color rgb 1 photons { reflection on refraction off } }
disc {
  MirrorPoint, MirrorNormal, 1.0
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
