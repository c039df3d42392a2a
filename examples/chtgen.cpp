// SPDX-License-Identifier: LGPL-2.1-or-later
// chtgen: writes a generated sequence with ground truth, as raw RGB video for a pipeline or as
// an OTB-layout folder for the benchmark, and prints the first frame's boxes as a roi string.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "colorhisttrack/boxlist.h"
#include "synth.h"

namespace
{

void usage()
{
    std::fprintf(stderr,
        "usage: chtgen [--width W] [--height H] [--frames N] [--targets T] [--seed S]\n"
        "              [--noise A] (--raw FILE | --otb DIR) [--print-roi [--roi-margin M]]\n"
        "  --raw FILE   packed RGB frames one after another, ground truth in FILE.gt\n"
        "               (one line per frame and target: frame id x y w h, 0-based)\n"
        "  --otb DIR    DIR/img/000001.png ... and DIR/groundtruth_rect.txt (1-based\n"
        "               x,y,w,h; groundtruth_rect.N.txt per target when T > 1)\n"
        "  --print-roi  print the first frame's boxes as \"x,y,w,h;...\"\n"
        "  --roi-margin M  grow the printed boxes by M pixels on each side\n");
}

bool intArg(int &i, int argc, char **argv, int *out)
{
    if (i + 1 >= argc)
        return false;
    char *end = nullptr;
    const long v = std::strtol(argv[++i], &end, 10);
    if (*end != '\0' || v < 0 || v > 100000)
        return false;
    *out = static_cast<int>(v);
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    int width = 640, height = 480, frames = 150, targets = 3, seed = 1, noise = 6;
    std::string raw, otb;
    bool printRoi = false;
    int margin = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        bool ok = true;
        if (a == "--width")
            ok = intArg(i, argc, argv, &width);
        else if (a == "--height")
            ok = intArg(i, argc, argv, &height);
        else if (a == "--frames")
            ok = intArg(i, argc, argv, &frames);
        else if (a == "--targets")
            ok = intArg(i, argc, argv, &targets);
        else if (a == "--seed")
            ok = intArg(i, argc, argv, &seed);
        else if (a == "--noise")
            ok = intArg(i, argc, argv, &noise);
        else if (a == "--raw" && i + 1 < argc)
            raw = argv[++i];
        else if (a == "--otb" && i + 1 < argc)
            otb = argv[++i];
        else if (a == "--print-roi")
            printRoi = true;
        else if (a == "--roi-margin")
            ok = intArg(i, argc, argv, &margin);
        else
            ok = false;
        if (!ok) {
            std::fprintf(stderr, "chtgen: bad argument \"%s\"\n", a.c_str());
            usage();
            return 2;
        }
    }
    if (width < 32 || height < 32 || frames < 1 || targets < 1) {
        std::fprintf(stderr, "chtgen: need width, height >= 32, frames >= 1, targets >= 1\n");
        return 2;
    }
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(
        width, height, frames, targets, static_cast<std::uint32_t>(seed));
    spec.noise = noise;
    cht::synth::SequenceGenerator gen(spec);

    if (!raw.empty()) {
        std::ofstream video(raw, std::ios::binary);
        std::ofstream truth(raw + ".gt");
        if (!video || !truth) {
            std::fprintf(
                stderr, "chtgen: cannot write %s: %s\n", raw.c_str(), std::strerror(errno));
            return 1;
        }
        std::vector<std::uint8_t> rgb;
        for (int n = 0; n < frames; ++n) {
            gen.render(n, rgb);
            video.write(reinterpret_cast<const char *>(rgb.data()),
                static_cast<std::streamsize>(rgb.size()));
            for (int t = 0; t < targets; ++t) {
                const cht::Box b = gen.truth(t, n);
                truth << n << ' ' << t + 1 << ' ' << b.x << ' ' << b.y << ' ' << b.width << ' '
                      << b.height << '\n';
            }
        }
    }
    if (!otb.empty()) {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::create_directories(fs::path(otb) / "img", ec);
        if (ec) {
            std::fprintf(
                stderr, "chtgen: cannot create %s: %s\n", otb.c_str(), ec.message().c_str());
            return 1;
        }
        std::vector<std::ofstream> truth;
        for (int t = 0; t < targets; ++t) {
            const std::string name = targets == 1
                ? "groundtruth_rect.txt"
                : "groundtruth_rect." + std::to_string(t + 1) + ".txt";
            truth.emplace_back(fs::path(otb) / name);
        }
        std::vector<std::uint8_t> rgb;
        for (int n = 0; n < frames; ++n) {
            gen.render(n, rgb);
            cv::Mat img(height, width, CV_8UC3, rgb.data());
            cv::Mat bgr;
            cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
            char file[32];
            std::snprintf(file, sizeof file, "%06d.png", n + 1);
            if (!cv::imwrite((fs::path(otb) / "img" / file).string(), bgr)) {
                std::fprintf(stderr, "chtgen: cannot write %s\n", file);
                return 1;
            }
            for (int t = 0; t < targets; ++t) {
                const cht::Box b = gen.truth(t, n);
                truth[static_cast<std::size_t>(t)] << b.x + 1 << ',' << b.y + 1 << ',' << b.width
                                                   << ',' << b.height << '\n';
            }
        }
    }
    if (printRoi) {
        std::vector<cht::Box> boxes;
        for (int t = 0; t < targets; ++t)
            boxes.push_back(cht::intersect(
                cht::expand(gen.truth(t, 0), margin), cht::Box{0, 0, width, height}));
        std::printf("%s\n", cht::formatBoxList(boxes).c_str());
    }
    return 0;
}
