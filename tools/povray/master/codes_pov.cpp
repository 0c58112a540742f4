// The patched POV-Ray master's direction codes behind a C interface, for codes_check.cpp
// (tests/povray/master_codes.sh compiles this with the patched tree's own flags, beside its
// core/lighting/photondirection.cpp). This file is part of the AGPL-3.0 series' tests.
#include "core/lighting/photondirection.h"

using pov::Vector3d;

extern "C" {

unsigned int pov_fs264_encode(double x, double y, double z) {
  return pov::EncodeFS264(Vector3d(x, y, z));
}
void pov_fs264_decode(unsigned int code, double* out) {
  const Vector3d d = pov::DecodeFS264(code);
  out[0] = d[pov::X], out[1] = d[pov::Y], out[2] = d[pov::Z];
}
unsigned int pov_oct24_encode(double x, double y, double z) {
  return pov::EncodeOct24(Vector3d(x, y, z));
}
void pov_oct24_decode(unsigned int code, double* out) {
  const Vector3d d = pov::DecodeOct24(code);
  out[0] = d[pov::X], out[1] = d[pov::Y], out[2] = d[pov::Z];
}
const unsigned short* pov_fs264_row_counts() {
  return pov::FS264RowCounts();
}
}
