// horizon.pov: light that reaches a floor from within a fraction of a degree of the horizon
// (issue 28). A spotlight 0.03 above the floor shines along +X at a short, low, vertical mirror
// cylinder (radius 0.1, 0.04 tall: a convex mirror that fans the beam out sideways). Reflection
// off a vertical surface keeps a ray's slope, so every reflected photon comes down at the slope
// it arrived with: from 0.57 degrees (rays that hit the mirror's foot) to 0 (level with the
// light), landing 0.3 to 15 units back toward the light. On the floor every stored direction
// is within 0.6 degrees of the horizon, most of them within a third of a degree.
// A scheme with a code row on the equator (legacy's theta byte 0, +-1.4 degrees; the first
// tuned16 table's row 0, +-0.36) decodes them to exactly horizontal, and POV-Ray's gather drops
// a photon that does not arrive from above the floor (N.d below epsilon): the floor goes dark.
// Only the mirror is a photon target; the floor stores no direct photons. The light is bright
// because at an elevation e the gather weighs a photon by about sin(e) / 0.1 (its 0.1 clamp).
// Render: povray +Ihorizon.pov +W160 +H120 -D (writes horizon.ph in the current directory).
#version 3.7;
// Declare=LoadMap=1 on the command line renders from an existing MapFile (load_file) instead.
#ifndef (MapFile) #declare MapFile = "horizon.ph"; #end
#ifndef (LoadMap) #declare LoadMap = 0; #end
// For the patched POV-Ray (tools/povray/): DirectionCode, ExactFile, LoadExact and PhotonCount
// as in mirror.pov (tools/render_impact.sh, tests/povray/patched_horizon.sh).
#ifndef (PhotonCount) #declare PhotonCount = 20000; #end

global_settings {
  assumed_gamma 1.0
  photons {
    count PhotonCount #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (DirectionCode) direction_code DirectionCode #end
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end
  }
}
camera { location <-1.2, 0.9, -2.6> look_at <-1.6, 0, 0> angle 60 }
light_source {
  <-3, 0.03, 0> color rgb 400
  spotlight point_at <0, 0.02, 0> radius 2.5 falloff 3
  photons { reflection on refraction off }
}
cylinder {
  <0, 0, 0>, <0, 0.04, 0>, 0.1
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 reflection 1 }
  photons { target reflection on refraction off collect off }
}
// The floor in front of the mirror would get the beam's direct light, a streak brighter than
// anything the photons bring. An unseen shade 1 unit from the light, up to where the ray to the
// mirror's foot (2.9 away, 0.03 lower) passes it, stops every ray that would land before the
// mirror and none that reaches it.
box {
  <-2.001, -0.01, -0.3>, <-1.999, 0.03 - 0.03 / 2.9, 0.3>
  pigment { rgb 0 }
  no_image no_reflection
}
plane { y, 0 pigment { rgb 0.8 } finish { ambient 0 diffuse 1 } }
