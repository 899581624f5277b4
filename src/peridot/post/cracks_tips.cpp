#include "peridot/post/cracks_tips.hpp"

#include <algorithm>
#include <cstddef>
#include <tuple>
#include <utility>
#include <vector>

namespace peridot::post::crack {

void track_tips(CrackHistory& h, double attach) {
  int tracks = 0;
  std::vector<Tip> prev;
  for (auto& fr : h.frames) {
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < fr.tips.size(); ++a)
      for (std::size_t b = 0; b < prev.size(); ++b)
        if (fr.tips[a].seed == prev[b].seed &&
            norm(fr.tips[a].position - prev[b].position) <= attach)
          pairs.emplace_back(norm(fr.tips[a].position - prev[b].position), a, b);
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> used_a(fr.tips.size(), 0), used_b(prev.size(), 0);
    for (auto [dist, a, b] : pairs)
      if (!used_a[a] && !used_b[b]) used_a[a] = used_b[b] = 1, fr.tips[a].track = prev[b].track;
    for (auto& t : fr.tips)
      if (t.track < 0) t.track = tracks++;
    prev = fr.tips;
  }
}

void fit_tip_speeds(CrackHistory& h, int fit_frames) {
  for (std::size_t k = 0; k < h.frames.size(); ++k)
    for (auto& t : h.frames[k].tips) {
      std::vector<std::pair<double, double>> pts;
      const int half = fit_frames / 2;
      int lo = static_cast<int>(k) - half, hi = lo + fit_frames - 1;
      const int last = static_cast<int>(h.frames.size()) - 1;
      if (lo < 0) hi -= lo, lo = 0;
      if (hi > last) lo -= hi - last, hi = last;
      lo = std::max(lo, 0);
      for (int q = lo; q <= hi; ++q)
        for (const auto& o : h.frames[q].tips)
          if (o.track == t.track) pts.emplace_back(h.frames[q].time, o.length);
      if (pts.size() < 2) continue;
      double mt = 0, ml = 0;
      for (auto [a, b] : pts) mt += a, ml += b;
      mt /= static_cast<double>(pts.size()), ml /= static_cast<double>(pts.size());
      double stt = 0, stl = 0;
      for (auto [a, b] : pts) stt += (a - mt) * (a - mt), stl += (a - mt) * (b - ml);
      t.speed = stt > 0 ? stl / stt : 0;
    }
}

}  // namespace peridot::post::crack
