// tuned16: the table (found by tools/tune_ring_table.cpp; what it is and why in tuned16.h) and
// its public API over the ring code machinery (ring_code.cpp).
#include "povcodec/codecs/tuned16.h"

#include <cmath>
#include <stdexcept>

#include "povcodec/codec.h"
#include "ring_code_private.h"

namespace povcodec {

namespace {

struct NorthRow {
  double latitude;  // radians
  uint16_t count;
  bool halfCell;  // offset 1/2 cell (ring_code.h's lngOffset), else 0
};

// The north half as tools/tune_ring_table --cpp prints it, row 0 on the equator, the last the
// north pole; row -k of the south half is row k at latitude -lat. The latitudes are the search's
// own doubles (17 significant digits, so they read back exactly): docs/tuned16.txt lists the
// same values, and tuned16_test checks the two agree. Reproduce with
//   build/tools/tune_ring_table --cpp    (under a minute on one core; deterministic)
constexpr std::array<NorthRow, 122> kNorth = {{
    {0, 400, false},
    {0.012438629267420794, 400, true},
    {0.024878917714161265, 400, false},
    {0.037323413839656455, 400, true},
    {0.049774658677034449, 400, false},
    {0.062235181645168093, 400, true},
    {0.074707493082368098, 400, false},
    {0.087194084246382961, 400, true},
    {0.099697419848092009, 400, false},
    {0.11221993556273654, 400, true},
    {0.12476403305238187, 400, false},
    {0.13733207747714821, 400, true},
    {0.14992639334726238, 400, false},
    {0.16254926286387855, 400, true},
    {0.17520292094154039, 400, false},
    {0.18788955354900161, 400, true},
    {0.20061129687963625, 400, false},
    {0.21337023320349052, 400, true},
    {0.22616839003769318, 400, false},
    {0.23900773931686548, 400, true},
    {0.25189019407476315, 400, false},
    {0.2648176092738655, 400, true},
    {0.27779178014619649, 400, false},
    {0.29081444136373491, 400, true},
    {0.30388726703841418, 400, false},
    {0.3170118698925331, 400, true},
    {0.33018980125875558, 400, false},
    {0.34342255025052104, 400, true},
    {0.35671154376204434, 400, false},
    {0.37005814895708505, 400, true},
    {0.38346366912099872, 400, false},
    {0.39692934780868527, 400, true},
    {0.4104563663558205, 400, false},
    {0.42404584470844514, 400, true},
    {0.43769884308214441, 400, false},
    {0.4514163603028688, 400, true},
    {0.46519933629570304, 400, false},
    {0.47904864959609678, 400, true},
    {0.49296511983863389, 400, false},
    {0.50694950775703262, 400, true},
    {0.52100251435455514, 400, false},
    {0.53512478256318841, 400, true},
    {0.54931689641405257, 400, false},
    {0.56006764421874056, 350, false},
    {0.57300851370294636, 350, true},
    {0.58605994674906725, 350, false},
    {0.59922136762187961, 350, true},
    {0.61249219560862134, 350, false},
    {0.62587183921186518, 350, true},
    {0.63935969283115912, 350, false},
    {0.65295513510384828, 350, true},
    {0.66665752309794624, 350, false},
    {0.68046619148254595, 350, true},
    {0.69438044837987056, 350, false},
    {0.70839957370609574, 350, true},
    {0.72252281751216896, 350, false},
    {0.73304393489901309, 300, false},
    {0.7456572168479304, 300, true},
    {0.75844386395519248, 300, false},
    {0.77139933172864239, 300, true},
    {0.7845194473322914, 300, false},
    {0.79780033907119674, 300, true},
    {0.81123838080895538, 300, false},
    {0.82483014799945142, 300, true},
    {0.83857237952573227, 300, false},
    {0.85246194617560089, 300, true},
    {0.86649582824269533, 300, false},
    {0.88067109146838884, 300, true},
    {0.89498486796122734, 300, false},
    {0.90585073958219064, 250, false},
    {0.91853175835642387, 250, true},
    {0.93145106597578087, 250, false},
    {0.94459831413884443, 250, true},
    {0.95796428278613543, 250, false},
    {0.97154062707526556, 250, true},
    {0.9853196915528537, 250, false},
    {0.99929436829469431, 250, true},
    {1.0134579882295118, 250, false},
    {1.0278042356912263, 250, true},
    {1.0384583761208468, 200, false},
    {1.0506915575090083, 200, true},
    {1.0632822099111847, 200, false},
    {1.0762040967247941, 200, true},
    {1.0894356253901702, 200, false},
    {1.1029584047341436, 200, true},
    {1.1167563398877238, 200, false},
    {1.1308150358111337, 200, true},
    {1.1451213858173375, 200, false},
    {1.1558980831865853, 160, false},
    {1.1682782844542636, 160, true},
    {1.1811104552941094, 160, false},
    {1.1943532506166554, 160, true},
    {1.2079735084048395, 160, false},
    {1.2219433735266527, 160, true},
    {1.2362386277711561, 160, false},
    {1.2472592153749109, 128, false},
    {1.2598953359271639, 128, true},
    {1.2730758174520007, 128, false},
    {1.2867422800658797, 128, true},
    {1.3008483322854323, 128, false},
    {1.312386166553329, 112, false},
    {1.3261120858581283, 112, true},
    {1.3369226462477015, 96, false},
    {1.3500053788820989, 96, true},
    {1.3637507329838594, 96, false},
    {1.3746450213690311, 80, false},
    {1.3876292792220362, 80, true},
    {1.4014193963226624, 80, false},
    {1.4130505950996466, 70, false},
    {1.4270044101503112, 70, true},
    {1.4387173351230449, 56, false},
    {1.4522197729285589, 56, true},
    {1.4640439384083703, 48, false},
    {1.4749664021471589, 40, false},
    {1.4883533602424337, 40, true},
    {1.500728098662202, 32, false},
    {1.5127110260335757, 28, false},
    {1.5246285867172924, 22, false},
    {1.5365631183166801, 17, false},
    {1.5496083128485592, 13, false},
    {1.5596663906188148, 13, true},
    {1.5707963267948966, 1, false},
}};

static_assert(kNorth.size() * 2 - 1 == kTuned16RowCount);

Tuned16Table buildTuned16Table() {
  Tuned16Table t;
  constexpr int kEquator = kTuned16RowCount / 2;
  for (int r = 0; r < kTuned16RowCount; ++r) {
    const NorthRow& n = kNorth[std::abs(r - kEquator)];
    t.lngCount[r] = n.count;
    t.latitude[r] = r < kEquator ? -n.latitude : n.latitude;
    t.lngOffset[r] = n.halfCell ? 0.5 : 0.0;
  }
  uint32_t base = 0;
  for (int r = 0; r < kTuned16RowCount; ++r) {
    t.latBase[r] = static_cast<uint16_t>(base);
    base += t.lngCount[r];
  }
  if (base != kTuned16CodeCount) throw std::logic_error("tuned16 table does not sum to 65536");
  return t;
}

std::shared_ptr<const RingCode> tuned16Shared() {
  static const std::shared_ptr<const RingCode> code =
      std::make_shared<RingCode>(tuned16RingTable());
  return code;
}

}  // namespace

const Tuned16Table& tuned16Table() {
  static const Tuned16Table table = buildTuned16Table();
  return table;
}

RingTable tuned16RingTable() {
  const Tuned16Table& f = tuned16Table();
  RingTable t;
  t.latitude.assign(f.latitude.begin(), f.latitude.end());
  t.lngCount.assign(f.lngCount.begin(), f.lngCount.end());
  t.lngOffset.assign(f.lngOffset.begin(), f.lngOffset.end());
  return t;
}

const RingCode& tuned16RingCode() {
  return *tuned16Shared();
}

uint16_t tuned16Encode(Vec3 d) {
  return static_cast<uint16_t>(tuned16RingCode().encodeNearest(d));
}
Vec3 tuned16Decode(uint16_t code) {
  return tuned16RingCode().decodeF32(code);
}
Vec3 tuned16DecodeTrig(uint16_t code) {
  return tuned16RingCode().decodeTrig(code);
}

std::unique_ptr<DirectionCodec> makeTuned16Codec() {
  RingCodecSpec s;
  s.name = "tuned16";
  s.summary =
      "16-bit ring code tuned for the smallest worst case (tools/tune_ring_table.cpp: 243 rows, "
      "staggered bands), nearest code, float hemisphere table";
  s.bits = 16;
  s.encoder = RingEncoder::nearest;
  s.decoder = RingDecoder::tableF32;
  return makeRingCodec(tuned16Shared(), std::move(s));
}

}  // namespace povcodec
