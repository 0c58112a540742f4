// beam.pov: a light beam through scattering media that grazes a floor. A spotlight above shines
// on ONE small mirror (a disc); the mirror throws its beam forward and 7 degrees down through a
// hollow box of scattering media onto a diffuse floor, which the beam reaches near grazing
// incidence (about 7 degrees above the floor) from 5 to 19 units out. Photons are stored both
// along the beam in the media (media photons, at most `media 8` per path) and where it lands
// (surface photons). POV-Ray deposits media photons only along paths that start inside the
// media, hence the mirror inside the box; the box reaches below the floor and past the beam's
// far end, so every surface photon lies on the floor (none on the box's faces). The light does
// not light the media directly (media_interaction off): the beam in the media is all photons.
// ScatteringType (default 2, Mie hazy: forward scattering, so the media gather depends on the
// stored directions) sets the phase function. Only the mirror is a photon target (direct
// photons are not stored): a photon at p came from L' = the light mirrored in the mirror's plane.
// Render: povray +Ibeam.pov +W64 +H48 -D (writes beam.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "beam.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end
// For the patched POV-Ray (tools/povray/): DirectionCode = "fs264" stores the directions with
// that direction_code, ExactFile = "NAME.exact" saves the exact directions too (save_exact),
// LoadExact = "NAME.exact" renders a loaded map with them (load_exact, tools/render_impact.sh);
// PhotonCount (default 20000) sets how many photons are shot.
#ifndef (PhotonCount) #declare PhotonCount = 20000; #end
#ifndef (ScatteringType) #declare ScatteringType = 2; #end

#declare Light = <-0.6, 3.5, 0.1>;
#declare MirrorPoint = <0, 1, 0>;
// normalize(normalize(Light - MirrorPoint) + normalize(<1, -tan(7 degrees), 0.05>)): the
// normal that halves the angle between the way back to the light and the beam's way out.
#declare MirrorNormal = <0.663657, 0.744021, 0.077413>;

global_settings {
  assumed_gamma 1.0
  photons {
    count PhotonCount media 8 #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (DirectionCode) direction_code DirectionCode #end
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <4, 6, -8> look_at <10, 0, 0.6> }
light_source {
  Light color rgb 1
  spotlight point_at MirrorPoint radius 6 falloff 9
  media_interaction off
  photons { reflection on refraction off }
}
disc {
  MirrorPoint, MirrorNormal, 0.25
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
box {
  <-0.5, -0.5, -1.5>, <24, 1.4, 2.5>
  pigment { rgbt 1 }
  hollow
  interior { media { scattering { ScatteringType, 0.04 } } }
  photons { pass_through }
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
