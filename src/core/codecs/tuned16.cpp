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
constexpr std::array<NorthRow, 122> kNorth = {{
    {0.0049922327423329764, 440, false}, {0.01497669822699893, 385, false},
    {0.026487332046303033, 385, true},   {0.038004250841057921, 385, false},
    {0.049530515630228068, 385, true},   {0.061069184038246231, 385, false},
    {0.072623309446380568, 385, true},   {0.084195940992734614, 385, false},
    {0.095790121874981371, 385, true},   {0.10740888935036341, 385, false},
    {0.11905527303842695, 385, true},    {0.13073229322375601, 385, false},
    {0.14244296255323824, 385, true},    {0.15419028264153337, 385, false},
    {0.165977244071073, 385, true},      {0.17780682384616181, 385, false},
    {0.18968198709024378, 385, true},    {0.2016056836513701, 385, false},
    {0.21358084810219907, 385, true},    {0.22561039634546493, 385, false},
    {0.23769722646261029, 385, true},    {0.24984421786515348, 385, false},
    {0.26205422620289098, 385, true},    {0.27433008675842874, 385, false},
    {0.28667460850675219, 385, true},    {0.29909057496385905, 385, false},
    {0.31158074079222747, 385, true},    {0.32414783180081608, 385, false},
    {0.33679454239916529, 385, true},    {0.34952353220286558, 385, false},
    {0.3623374251849244, 385, true},     {0.37523880712986779, 385, false},
    {0.38823022478510671, 385, true},    {0.40131418076914049, 385, false},
    {0.41449313272292315, 385, true},    {0.42776949076396475, 385, false},
    {0.44114561409179986, 385, true},    {0.45462381013935471, 385, false},
    {0.46820632863251632, 385, true},    {0.4818953615901328, 385, false},
    {0.49569303908084872, 385, true},    {0.50960142497994054, 385, false},
    {0.52362251527205017, 385, true},    {0.53775823465665418, 385, false},
    {0.5520104331535316, 385, true},     {0.56638088101096606, 385, false},
    {0.58087126785711352, 385, true},    {0.59548319675957173, 385, false},
    {0.61018935955941078, 385, true},    {0.62497412189223356, 385, false},
    {0.63983768488404302, 385, true},    {0.65478018855927211, 385, false},
    {0.66607798608934043, 308, false},   {0.6780235544668709, 308, true},
    {0.69017130369861679, 308, false},   {0.70252228184624221, 308, true},
    {0.71507743258956047, 308, false},   {0.72783758843747215, 308, true},
    {0.74080346393890095, 308, false},   {0.75397564974236375, 308, true},
    {0.76735460495827312, 308, false},   {0.78094064952124254, 308, true},
    {0.79473395909828781, 308, false},   {0.80873455575386499, 308, true},
    {0.8229423028580729, 308, false},    {0.83735689575169081, 308, true},
    {0.85197785665438153, 308, false},   {0.86673936305049715, 308, true},
    {0.88162944751851358, 308, false},   {0.89664584335988518, 308, true},
    {0.91178627623836994, 308, false},   {0.92305950160206285, 231, false},
    {0.93452437119356047, 231, true},    {0.94634076660750921, 231, false},
    {0.95850620304670131, 231, true},    {0.97101791142189908, 231, false},
    {0.98387282647097329, 231, true},    {0.99706756893761206, 231, false},
    {1.0105984328418269, 231, true},     {1.0244613710531936, 231, false},
    {1.0386519791668258, 231, true},     {1.0495101042210411, 198, false},
    {1.0618267390427796, 198, true},     {1.0745698085153566, 198, false},
    {1.0877327875002036, 198, true},     {1.1013086331926669, 198, false},
    {1.1152897639061852, 198, true},     {1.1296680463427937, 198, false},
    {1.1407093581490722, 165, false},    {1.1529581532546971, 165, true},
    {1.1657418951575238, 165, false},    {1.1790486732944347, 165, true},
    {1.1928656716109796, 165, false},    {1.2071791515887169, 165, true},
    {1.2219115108383525, 165, false},    {1.233435615008093, 132, false},
    {1.2458828501939951, 132, true},     {1.2590118202143283, 132, false},
    {1.2728000634528049, 132, true},     {1.2872233404071558, 132, false},
    {1.3021014701831424, 132, true},     {1.3173392259828596, 132, false},
    {1.3284702306517315, 98, false},     {1.3414427984724155, 98, true},
    {1.3553215390774993, 98, false},     {1.3700037441212014, 98, true},
    {1.3809338782250957, 78, false},     {1.394186761382135, 78, true},
    {1.4085584210873883, 78, false},     {1.4196604551254286, 63, false},
    {1.4332008585123663, 63, true},      {1.4479639552465857, 63, false},
    {1.4598440354698412, 48, false},     {1.4740622071809135, 48, true},
    {1.4850563680931843, 36, false},     {1.4989695631950686, 36, true},
    {1.5118773107355907, 28, false},     {1.5249720613304447, 21, false},
    {1.537059596661551, 15, true},       {1.5494064555449532, 11, false},
    {1.5594173368851578, 7, true},       {1.5707963267948966, 1, false},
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

namespace {

// Both tables' coders: the nearest encoder and the float hemisphere table.
std::unique_ptr<DirectionCodec> makeTableCodec(std::shared_ptr<const RingCode> code,
                                               std::string name, std::string summary) {
  RingCodecSpec s;
  s.name = std::move(name);
  s.summary = std::move(summary);
  s.bits = 16;
  s.encoder = RingEncoder::nearest;
  s.decoder = RingDecoder::tableF32;
  return makeRingCodec(std::move(code), std::move(s));
}

}  // namespace

std::unique_ptr<DirectionCodec> makeTuned16Codec() {
  return makeTableCodec(
      tuned16Shared(), "tuned16",
      "16-bit ring code tuned for the smallest worst case (tools/tune_ring_table.cpp: " +
          std::to_string(kTuned16RowCount) +
          " rows, staggered bands, none on the equator), nearest code, float hemisphere table");
}

std::unique_ptr<DirectionCodec> makeTuned16V1Codec() {
  return makeTableCodec(
      tuned16V1Shared(), "tuned16-v1",
      "the first tuned16 table (243 rows, row 121 on the equator: not horizon-safe), kept to read "
      "maps written with it; nearest code, float hemisphere table");
}

}  // namespace povcodec
