// examples/annex-a.scn (the seed's Annex A), translated by hand into POV-Ray 3.7 SDL as
// docs/language.md, section 6, says: the same left-handed world; the eye at the origin looking
// +z with a horizontal field of view of 0.8 rad; finish { ambient A diffuse kd phong ks
// phong_size n reflection ks } (the language's `reflect` defaults to `ks`); a parallel light;
// max_trace_level = Lancer's --depth + 1. Colours are the language's 0..255 divided by 255.
//
//   povray +Iannex-a.pov +Oannex-a.png +FN +W800 +H600 -A -D File_Gamma=1.0 Declare=Depth=5
#version 3.7;
#ifndef (Depth) #declare Depth = 5; #end

// ambient 0.4: a white ambient light, applied through each finish's ambient.
#declare Ambient = 0.4;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level Depth + 1 }

// camera distance 5000 angle 0.8: a pinhole (no aperture), so distance has no effect.
camera {
  perspective
  location <0, 0, 0>
  direction <0, 0, 1>
  right x * image_width / image_height
  up y
  angle degrees(0.8)
}

// put light rotation 0,0,0 intensity 0.3: light from straight above, travelling along -y.
// The location only needs to be far beyond the scene: POV-Ray's shadow rays of a parallel
// light stop at the plane of its location.
light_source { <0, 1e5, 0> color rgb 0.3 parallel point_at <0, 0, 0> }

// let boule = sphere center -500,-450,4500 radius 100 kd 1 ks 1 phong 2 color 255,20,20 end
// repeat(boule, 300, 0, 0, 5): five copies, 300 apart along x.
#declare Boule = texture {
  pigment { color rgb <255, 20, 20> / 255 }
  finish { ambient Ambient diffuse 1.0 phong 1.0 phong_size 2 reflection 1.0 }
}
#declare I = 0;
#while (I < 5)
  sphere { <-500 + 300 * I, -450, 4500>, 100 texture { Boule } }
  #declare I = I + 1;
#end

// put sphere center 0,-500,8000 radius 2000 kd 0.8 ks 1 phong 4 color 240,240,240 end
sphere {
  <0, -500, 8000>, 2000
  texture {
    pigment { color rgb <240, 240, 240> / 255 }
    finish { ambient Ambient diffuse 0.8 phong 1.0 phong_size 4 reflection 1.0 }
  }
}

// put plane rotation 0.08,0,0 shift -520 kd 0.8 ks 0.2 phong 1.5 color 200,200,200 end
// Normal Rx(0.08)·(0,1,0) = (0, cos 0.08, sin 0.08); the points p with n·p = -520.
plane {
  <0, cos(0.08), sin(0.08)>, -520
  texture {
    pigment { color rgb <200, 200, 200> / 255 }
    finish { ambient Ambient diffuse 0.8 phong 0.2 phong_size 1.5 reflection 0.2 }
  }
}
