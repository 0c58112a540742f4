// tuned16: the table (found by tools/tune_ring_table.cpp; what it is and why in tuned16.h) and
// its public API over the ring code machinery (ring_code.cpp).
#include "povcodec/codecs/tuned16.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "povcodec/codec.h"
#include "ring_code_private.h"

namespace povcodec {

namespace {

struct NorthRow {
  double latitude;  // radians
  uint16_t count;
  bool halfCell;  // offset 1/2 cell (ring_code.h's lngOffset), else 0
};

// The north halves as tools/tune_ring_table --cpp prints them, row 0 the first north of the
// equator (tuned16) or on it (tuned16-v1, --equator-row), the last the north pole. The south
// half mirrors each: row -k is row k at latitude -lat (tuned16: row 0 and its mirror are two
// rows; tuned16-v1: row 0 is its own mirror). The latitudes are the search's own doubles (17
// significant digits, so they read back exactly): docs/tuned16.txt and docs/tuned16-v1.txt
// list the same values, and tuned16_test checks the two agree. Reproduce with
//   build/tools/tune_ring_table --cpp                  (deterministic; a few minutes on one core)
//   build/tools/tune_ring_table --equator-row --cpp    (tuned16-v1)
constexpr std::array<NorthRow, 119> kNorth = {{
    {0.0050360663523524168, 440, false}, {0.018809716300872276, 440, true},
    {0.032585379397095576, 440, false},  {0.046364972964228264, 440, true},
    {0.060150408492680822, 440, false},  {0.073943589140298693, 440, true},
    {0.08774640973236239, 440, false},   {0.10156075092879187, 440, true},
    {0.11538847839089009, 440, false},   {0.12923143944831705, 440, true},
    {0.14309146309908971, 440, false},   {0.15697035417678656, 440, true},
    {0.17086989501706068, 440, false},   {0.18479184045810054, 440, true},
    {0.19873791700737364, 440, false},   {0.21270982034185704, 440, true},
    {0.2267092153080372, 440, false},    {0.24073773175562768, 440, true},
    {0.25479696370431254, 440, false},   {0.26888846934374638, 440, true},
    {0.28301376770052827, 440, false},   {0.29359307469551987, 396, false},
    {0.30666055392584796, 396, true},    {0.31978179236577137, 396, false},
    {0.3329583523712274, 396, true},     {0.34619173380391549, 396, false},
    {0.3594833706982718, 396, true},     {0.3728346329279818, 396, false},
    {0.38624682870575044, 396, true},    {0.39972120041701864, 396, false},
    {0.41325892795299013, 396, true},    {0.42686112954388755, 396, false},
    {0.44052886009243947, 396, true},    {0.45426311200713748, 396, false},
    {0.46806481686874801, 396, true},    {0.48193484376380036, 396, false},
    {0.49587400261761239, 396, true},    {0.50988304169452081, 396, false},
    {0.52396264926439473, 396, true},    {0.53446315185917737, 352, false},
    {0.54738378796306453, 352, true},    {0.5604123274506454, 352, false},
    {0.57354838952369969, 352, true},    {0.58679157838539009, 352, false},
    {0.60014148240700549, 352, true},    {0.61359766829516615, 352, false},
    {0.62715968192507987, 352, true},    {0.64082704417425895, 352, false},
    {0.65459924675623882, 352, true},    {0.66847575305383333, 352, false},
    {0.68245599395285339, 352, true},    {0.6965393661755932, 352, false},
    {0.70702685413710598, 308, false},   {0.71981504078732916, 308, true},
    {0.73276368764171262, 308, false},   {0.74586928085759652, 308, true},
    {0.75912854990321943, 308, false},   {0.7725384217286102, 308, true},
    {0.78609598410230208, 308, false},   {0.79979845728061183, 308, true},
    {0.81364316817668825, 308, false},   {0.82762752869584322, 308, true},
    {0.84174901823716464, 308, false},   {0.85600516869490029, 308, true},
    {0.86684437172519513, 264, false},   {0.87974225992663879, 264, true},
    {0.89285245688468395, 264, false},   {0.90616726580904228, 264, true},
    {0.91967968901162889, 264, false},   {0.93338328541970039, 264, true},
    {0.94727205891948452, 264, false},   {0.9613403733640169, 264, true},
    {0.97558288257959491, 264, false},   {0.98624931404094562, 220, false},
    {0.99880845431125653, 220, true},    {1.0116657754200089, 220, false},
    {1.0248040031267061, 220, true},     {1.0382082879672656, 220, false},
    {1.0518655586469758, 220, true},     {1.0657640870806027, 220, false},
    {1.0798931742546887, 220, true},     {1.0942429269148133, 220, false},
    {1.1048987293562527, 176, false},    {1.1171710069111582, 176, true},
    {1.1298643548063474, 176, false},    {1.1429423772311669, 176, true},
    {1.1563758993757904, 176, false},    {1.1701404859933624, 176, true},
    {1.1842149798680968, 176, false},    {1.1952603780520545, 154, false},
    {1.208581569721201, 154, true},      {1.2222964442559969, 154, false},
    {1.2363747711106303, 154, true},     {1.250790353534005, 154, false},
    {1.262583232793643, 132, false},     {1.2763241924231641, 132, true},
    {1.2904913535864941, 132, false},    {1.3017325945453613, 110, false},
    {1.3149006853317533, 110, true},     {1.3286468636467323, 110, false},
    {1.3429061904782451, 110, true},     {1.3539061636841176, 90, false},
    {1.3672366936588567, 90, true},      {1.3812487649561678, 90, false},
    {1.3924121947565737, 72, false},     {1.4053697941187906, 72, true},
    {1.4192362371776377, 72, false},     {1.4309132121246715, 60, false},
    {1.4446452975724697, 60, true},      {1.4562261397171254, 48, false},
    {1.4697273339551211, 48, true},      {1.48123796757362, 43, false},
    {1.4926522684081804, 36, false},     {1.5038549670876511, 31, false},
    {1.5152481965318456, 27, false},     {1.5275320905156144, 22, false},
    {1.5405919271173265, 16, false},     {1.5534248771399737, 56, true},
    {1.5707963267948966, 1, false},
}};

constexpr std::array<NorthRow, 122> kNorthV1 = {{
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

static_assert(kNorth.size() * 2 == kTuned16RowCount && kNorth[0].latitude > 0);
static_assert(kNorthV1.size() * 2 - 1 == kTuned16V1RowCount && kNorthV1[0].latitude == 0);

template <size_t N>
Tuned16Table buildTable(const std::array<NorthRow, N>& north) {
  // Row 0 on the equator is its own mirror; otherwise it and its mirror are two rows.
  const bool equatorRow = north[0].latitude == 0;
  std::vector<NorthRow> rows;
  for (size_t k = N; k-- > (equatorRow ? 1 : 0);)
    rows.push_back({-north[k].latitude, north[k].count, north[k].halfCell});
  rows.insert(rows.end(), north.begin(), north.end());
  Tuned16Table t;
  t.rowCount = static_cast<int>(rows.size());
  uint32_t base = 0;
  for (const NorthRow& r : rows) {
    t.lngCount.push_back(r.count);
    t.latBase.push_back(static_cast<uint16_t>(base));
    t.latitude.push_back(r.latitude);
    t.lngOffset.push_back(r.halfCell ? 0.5 : 0.0);
    base += r.count;
  }
  if (base != kTuned16CodeCount) throw std::logic_error("tuned16 table does not sum to 65536");
  return t;
}

RingTable ringTableOf(const Tuned16Table& f) {
  RingTable t;
  t.latitude.assign(f.latitude.begin(), f.latitude.end());
  t.lngCount.assign(f.lngCount.begin(), f.lngCount.end());
  t.lngOffset.assign(f.lngOffset.begin(), f.lngOffset.end());
  return t;
}

std::shared_ptr<const RingCode> tuned16Shared() {
  static const std::shared_ptr<const RingCode> code =
      std::make_shared<RingCode>(ringTableOf(tuned16Table()));
  return code;
}
std::shared_ptr<const RingCode> tuned16V1Shared() {
  static const std::shared_ptr<const RingCode> code =
      std::make_shared<RingCode>(ringTableOf(tuned16V1Table()));
  return code;
}

}  // namespace

const Tuned16Table& tuned16Table() {
  static const Tuned16Table table = buildTable(kNorth);
  return table;
}
const Tuned16Table& tuned16V1Table() {
  static const Tuned16Table table = buildTable(kNorthV1);
  return table;
}

RingTable tuned16RingTable() {
  return ringTableOf(tuned16Table());
}

const RingCode& tuned16RingCode() {
  return *tuned16Shared();
}
const RingCode& tuned16V1RingCode() {
  return *tuned16V1Shared();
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
  s.summary = "16-bit ring code tuned for the smallest worst case (tools/tune_ring_table.cpp: " +
              std::to_string(kTuned16RowCount) +
              " rows, staggered bands, none on the equator), nearest code, float hemisphere table";
  s.bits = 16;
  s.encoder = RingEncoder::nearest;
  s.decoder = RingDecoder::tableF32;
  return makeRingCodec(tuned16Shared(), std::move(s));
}

std::unique_ptr<DirectionCodec> makeTuned16V1Codec() {
  RingCodecSpec s;
  s.name = "tuned16-v1";
  s.summary =
      "the first tuned16 table (243 rows, row 121 on the equator: not horizon-safe), kept to read "
      "maps written with it; nearest code, float hemisphere table";
  s.bits = 16;
  s.encoder = RingEncoder::nearest;
  s.decoder = RingDecoder::tableF32;
  return makeRingCodec(tuned16V1Shared(), std::move(s));
}

}  // namespace povcodec
