// SPDX-License-Identifier: LGPL-2.1-or-later
// chtcost: the tracking core alone on a crowd, for instruction counts (callgrind) and for
// comparing boxes between two builds. It links neither GStreamer nor OpenCV (valgrind cannot
// run OpenCV's libhwy), so `valgrind --tool=callgrind
// --toggle-collect='cht::MultiTracker::update*'` counts exactly the per-frame tracking work.
//
//   chtcost --crowd N [--box WxH] [--frames F] [--dump FILE]   generated 720x576 crowd
//   chtcost --raw FILE W H --targets N [--box WxH] [--frames F] packed RGB frames (vtest.avi)
//   chtcost --one [--frames F]                                 one 70x110 target at 720x576
// Common: --threads T (default 1), --boxes FILE (every report, one line each), --set KEY=VALUE
// (patch-area, max-upsample, scale-interval, local-radius, search-radius, search-block, prune,
// template, scale).
// --dump writes the generated frames as raw RGB (for a later --raw run under valgrind, so that
// rendering is not counted or slowed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "colorhisttrack/multitracker.h"
#include "spread.h"
#include "synth.h"

namespace
{

[[noreturn]] void usage(const char *why)
{
    std::fprintf(stderr, "chtcost: %s (see the comment at the top of bench/chtcost.cpp)\n", why);
    std::exit(2);
}

using chtbench::spreadBoxes;

void set(cht::TrackerParams &p, const std::string &kv)
{
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
        usage("--set wants KEY=VALUE");
    const std::string k = kv.substr(0, eq);
    const double v = std::atof(kv.c_str() + eq + 1);
    if (k == "patch-area")
        p.templateCue.patchArea = static_cast<int>(v);
    else if (k == "max-upsample")
        p.templateCue.maxUpsample = v;
    else if (k == "scale-interval")
        p.scale.interval = static_cast<int>(v);
    else if (k == "local-radius")
        p.local.radius = static_cast<int>(v);
    else if (k == "search-radius")
        p.searchRadius = static_cast<int>(v);
    else if (k == "search-block")
        p.searchBlock = static_cast<int>(v);
    else if (k == "prune")
        p.pruneSearch = v != 0;
    else if (k == "template")
        p.templateCue.enabled = v != 0;
    else if (k == "scale")
        p.scale.enabled = v != 0;
    else
        usage(("unknown key " + k).c_str());
}

} // namespace

int main(int argc, char **argv)
{
    int crowd = 0, targets = 0, frames = 30, threads = 1, bw = 32, bh = 64;
    int rawW = 0, rawH = 0;
    bool one = false;
    std::string raw, boxesFile, dump;
    cht::TrackerParams params;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> const char * {
            if (i + 1 >= argc)
                usage(("missing value after " + a).c_str());
            return argv[++i];
        };
        if (a == "--crowd")
            crowd = std::atoi(next());
        else if (a == "--one")
            one = true;
        else if (a == "--raw") {
            raw = next();
            rawW = std::atoi(next());
            rawH = std::atoi(next());
        } else if (a == "--targets")
            targets = std::atoi(next());
        else if (a == "--frames")
            frames = std::atoi(next());
        else if (a == "--threads")
            threads = std::atoi(next());
        else if (a == "--box") {
            if (std::sscanf(next(), "%dx%d", &bw, &bh) != 2)
                usage("--box wants WxH");
        } else if (a == "--boxes")
            boxesFile = next();
        else if (a == "--dump")
            dump = next();
        else if (a == "--set")
            set(params, next());
        else
            usage(("unknown option " + a).c_str());
    }

    int width = 720, height = 576;
    std::vector<std::vector<std::uint8_t>> rgb;
    std::vector<cht::Box> starts;
    if (crowd > 0 || one) {
        cht::synth::SequenceSpec spec
            = cht::synth::defaultScene(720, 576, frames + 1, one ? 1 : crowd, one ? 77 : 91);
        if (one) {
            spec.targets[0].width = 70;
            spec.targets[0].height = 110;
            spec.targets[0].x0 = 360;
            spec.targets[0].y0 = 192;
        }
        cht::synth::SequenceGenerator g(spec);
        rgb.resize(static_cast<std::size_t>(frames) + 1);
        for (int n = 0; n <= frames; ++n)
            g.render(n, rgb[static_cast<std::size_t>(n)]);
        for (int t = 0; t < static_cast<int>(spec.targets.size()); ++t)
            starts.push_back(g.truth(t, 0));
        if (!dump.empty()) {
            FILE *f = std::fopen(dump.c_str(), "wb");
            for (const auto &fr : rgb)
                std::fwrite(fr.data(), 1, fr.size(), f);
            std::fclose(f);
            FILE *b = std::fopen((dump + ".boxes").c_str(), "w");
            for (const auto &s : starts)
                std::fprintf(b, "%d %d %d %d\n", s.x, s.y, s.width, s.height);
            std::fclose(b);
            return 0;
        }
    } else if (!raw.empty()) {
        width = rawW;
        height = rawH;
        const std::size_t size = static_cast<std::size_t>(width) * height * 3;
        FILE *f = std::fopen(raw.c_str(), "rb");
        if (!f)
            usage("cannot open the raw file");
        for (int n = 0; n <= frames; ++n) {
            std::vector<std::uint8_t> fr(size);
            if (std::fread(fr.data(), 1, size, f) != size)
                break;
            rgb.push_back(std::move(fr));
        }
        std::fclose(f);
        // Starting boxes: RAW.boxes when there is one (a --dump), else the benchmark's grid.
        if (FILE *b = std::fopen((raw + ".boxes").c_str(), "r")) {
            cht::Box s;
            while (std::fscanf(b, "%d %d %d %d", &s.x, &s.y, &s.width, &s.height) == 4)
                starts.push_back(s);
            std::fclose(b);
            if (targets > 0 && targets < static_cast<int>(starts.size()))
                starts.resize(static_cast<std::size_t>(targets));
        } else {
            starts = spreadBoxes(targets, width, height, bw, bh);
        }
    } else {
        usage("say --crowd, --one or --raw");
    }
    if (rgb.size() < 2)
        usage("fewer than two frames");

    cht::MultiTracker tracker(params, static_cast<unsigned>(threads));
    auto view = [&](std::size_t n) {
        return cht::ImageView::packed(
            cht::PixelFormat::RGB, rgb[n].data(), width * 3, width, height);
    };
    for (std::size_t t = 0; t < starts.size(); ++t)
        if (cht::Status s = tracker.add(static_cast<std::uint32_t>(t + 1), view(0), starts[t]); !s)
            std::fprintf(stderr, "chtcost: target %zu: %s\n", t + 1, s.message().c_str());
    FILE *out = boxesFile.empty() ? nullptr : std::fopen(boxesFile.c_str(), "w");
    const auto t0 = std::chrono::steady_clock::now();
    tracker.update(view(0)); // the fresh targets report their start
    for (std::size_t n = 1; n < rgb.size(); ++n) {
        const auto reports = tracker.update(view(n));
        if (out)
            for (const auto &r : reports)
                std::fprintf(out, "%zu %u %d %d %d %d %.9g %d\n", n, r.id, r.box.x, r.box.y,
                    r.box.width, r.box.height, r.confidence, static_cast<int>(r.state));
    }
    const double ms
        = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (out)
        std::fclose(out);
    std::printf("%zu targets, %zu frames %dx%d: %.2f ms per frame (wall clock, load-dependent)\n",
        starts.size(), rgb.size() - 1, width, height, ms / static_cast<double>(rgb.size() - 1));
    cht::PruneStats pruned;
    for (std::size_t t = 0; t < starts.size(); ++t)
        if (const cht::Tracker *one = tracker.find(static_cast<std::uint32_t>(t + 1))) {
            pruned.blocks += one->pruneStats().blocks;
            pruned.opened += one->pruneStats().opened;
        }
    if (pruned.blocks > 0)
        std::printf("pruned search: %lld of %lld blocks opened (%.1f %%)\n", pruned.opened,
            pruned.blocks, 100.0 * static_cast<double>(pruned.opened) / pruned.blocks);
    return 0;
}
