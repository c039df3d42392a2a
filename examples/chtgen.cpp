// SPDX-License-Identifier: LGPL-2.1-or-later
// chtgen: writes a generated sequence with ground truth, as raw RGB video for a pipeline or as
// an OTB-layout folder for the benchmark, and prints the first frame's boxes as a roi string;
// writes the paper-like scenes (scenes.h) as OTB-layout folders of JPEG frames.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "colorhisttrack/boxlist.h"
#include "scenes.h"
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
        "  --roi-margin M  grow the printed boxes by M pixels on each side\n"
        "\n"
        "       chtgen --scene NAME [--out DIR] [--seed S] [--frames N] [--still F FILE]\n"
        "       chtgen --scenes-all DIR [--seed S] [--frames N]\n"
        "       chtgen --list-scenes\n"
        "  --scene NAME       one paper-like scene: DIR/<Scene>_<target>/img/000001.jpg ...,\n"
        "                     groundtruth_rect.txt (1-based x,y,w,h; NaN,NaN,NaN,NaN where the\n"
        "                     target is hidden) and meta.json; a multi-target scene goes to\n"
        "                     DIR/<Scene>/ with groundtruth_rect.N.txt per target and\n"
        "                     gt.txt (MOTChallenge, for chtbench --mot)\n"
        "  --scenes-all DIR   every scene into DIR\n"
        "  --frames N         only the first N frames (default: the scene's length)\n"
        "  --still F FILE     write frame F (1-based) at half size with the boxes drawn (alone,\n"
        "                     without --out, only that frame is rendered)\n"
        "  --list-scenes      the scene names, one a line, with their targets\n");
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

namespace fs = std::filesystem;

std::string jsonString(const std::string &text)
{
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\')
            out += '\\';
        if (static_cast<unsigned char>(c) < 0x20)
            continue;
        out += c;
    }
    return out + "\"";
}

std::string jsonFrames(const std::vector<int> &frames)
{
    std::string out = "[";
    for (std::size_t i = 0; i < frames.size(); ++i)
        out += (i ? ", " : "") + std::to_string(frames[i]);
    return out + "]";
}

std::string truthLine(const cht::Box &b)
{
    if (b.empty())
        return "NaN,NaN,NaN,NaN\n";
    return std::to_string(b.x + 1) + ',' + std::to_string(b.y + 1) + ',' + std::to_string(b.width)
        + ',' + std::to_string(b.height) + '\n';
}

cv::Mat toMat(const std::vector<std::uint8_t> &rgb, const cht::synth::SceneInfo &info)
{
    cv::Mat img(info.height, info.width, CV_8UC3, const_cast<std::uint8_t *>(rgb.data()));
    cv::Mat out;
    cv::cvtColor(img, out, info.gray ? cv::COLOR_RGB2GRAY : cv::COLOR_RGB2BGR);
    return out;
}

// Frame `img` at half size with the ground-truth boxes drawn: a picture for the docs.
bool writeStill(const cv::Mat &img, const std::vector<cht::Box> &boxes, const std::string &file)
{
    cv::Mat still;
    if (img.channels() == 1)
        cv::cvtColor(img, still, cv::COLOR_GRAY2BGR);
    else
        still = img.clone();
    for (const cht::Box &b : boxes)
        if (!b.empty())
            cv::rectangle(still, cv::Rect(b.x, b.y, b.width, b.height), cv::Scalar(40, 230, 40), 2);
    cv::resize(still, still, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
    if (!cv::imwrite(file, still, {cv::IMWRITE_JPEG_QUALITY, 60})) {
        std::fprintf(stderr, "chtgen: cannot write %s\n", file.c_str());
        return false;
    }
    return true;
}

// Writes one scene; returns false after printing why.
bool writeScene(const cht::synth::Scene &scene, const fs::path &dir, int maxFrames, int stillFrame,
    const std::string &stillFile)
{
    const cht::synth::SceneInfo &info = scene.info();
    const int frames = maxFrames > 0 ? std::min(maxFrames, info.frames) : info.frames;
    const int targets = scene.targetCount();
    // One folder per target, or one for all of them in a multi-target scene.
    std::vector<fs::path> folders;
    if (info.multiTarget)
        folders.push_back(dir / info.name);
    else
        for (const auto &t : info.targets)
            folders.push_back(dir / (info.name + "_" + t.name));
    for (const fs::path &f : folders) {
        std::error_code ec;
        fs::remove_all(f / "img", ec);
        fs::create_directories(f / "img", ec);
        if (ec) {
            std::fprintf(stderr, "chtgen: cannot create %s: %s\n", (f / "img").c_str(),
                ec.message().c_str());
            return false;
        }
    }
    std::vector<std::string> truth(static_cast<std::size_t>(targets));
    std::vector<std::vector<int>> hidden(static_cast<std::size_t>(targets));
    std::vector<cht::Box> first(static_cast<std::size_t>(targets));
    std::string mot; // a multi-target scene's MOTChallenge gt.txt: frame,id,x,y,w,h,1,-1,-1,-1
    const std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY, 90};
    std::vector<std::uint8_t> rgb;
    for (int n = 0; n < frames; ++n) {
        std::vector<cht::Box> boxes;
        scene.render(n, rgb, boxes);
        char name[32];
        std::snprintf(name, sizeof name, "%06d.jpg", n + 1);
        const fs::path written = folders[0] / "img" / name;
        const cv::Mat img = toMat(rgb, info);
        if (!cv::imwrite(written.string(), img, params)) {
            std::fprintf(stderr, "chtgen: cannot write %s\n", written.c_str());
            return false;
        }
        // The other targets' folders get the same bytes (a hard link where the file system
        // allows one).
        for (std::size_t f = 1; f < folders.size(); ++f) {
            const fs::path copy = folders[f] / "img" / name;
            std::error_code ec;
            fs::create_hard_link(written, copy, ec);
            if (ec)
                fs::copy_file(written, copy, fs::copy_options::overwrite_existing, ec);
            if (ec) {
                std::fprintf(
                    stderr, "chtgen: cannot write %s: %s\n", copy.c_str(), ec.message().c_str());
                return false;
            }
        }
        for (int t = 0; t < targets; ++t) {
            const cht::Box &b = boxes[static_cast<std::size_t>(t)];
            truth[static_cast<std::size_t>(t)] += truthLine(b);
            if (b.empty())
                hidden[static_cast<std::size_t>(t)].push_back(n + 1);
            if (n == 0)
                first[static_cast<std::size_t>(t)] = b;
            if (!b.empty())
                mot += std::to_string(n + 1) + "," + std::to_string(t + 1) + ","
                    + std::to_string(b.x + 1) + "," + std::to_string(b.y + 1) + ","
                    + std::to_string(b.width) + "," + std::to_string(b.height) + ",1,-1,-1,-1\n";
        }
        if (n + 1 == stillFrame && !writeStill(img, boxes, stillFile))
            return false;
    }
    auto writeText = [](const fs::path &file, const std::string &text) {
        std::ofstream out(file);
        out << text;
        out.close();
        if (!out) {
            std::fprintf(stderr, "chtgen: cannot write %s\n", file.c_str());
            return false;
        }
        return true;
    };
    auto common = [&](std::string &m) {
        m += "  \"scene\": " + jsonString(info.name) + ",\n";
        m += "  \"seed\": " + std::to_string(info.seed) + ",\n";
        m += "  \"generator\": "
            + jsonString("chtgen --scene " + info.name + " --seed " + std::to_string(info.seed))
            + ",\n";
        m += "  \"description\": " + jsonString(info.description) + ",\n";
        m += "  \"tests\": " + jsonString(info.tests) + ",\n";
        m += "  \"frames\": " + std::to_string(frames) + ",\n";
        m += "  \"width\": " + std::to_string(info.width) + ",\n";
        m += "  \"height\": " + std::to_string(info.height) + ",\n";
        m += "  \"channels\": " + std::string(info.gray ? "1" : "3") + ",\n";
        m += "  \"color\": " + std::string(info.gray ? "\"gray\"" : "\"color\"") + ",\n";
        m += "  \"ext\": \".jpg\",\n  \"jpeg_quality\": 90,\n";
        m += "  \"gt_kind\": \"otb\",\n";
    };
    for (std::size_t f = 0; f < folders.size(); ++f) {
        std::string m = "{\n  \"name\": " + jsonString(folders[f].filename().string()) + ",\n";
        common(m);
        if (info.multiTarget) {
            m += "  \"targets\": [\n";
            for (int t = 0; t < targets; ++t) {
                const auto ti = static_cast<std::size_t>(t);
                m += "    {\"name\": " + jsonString(info.targets[ti].name) + ", \"groundtruth\": "
                    + jsonString("groundtruth_rect." + std::to_string(t + 1) + ".txt")
                    + ", \"hidden_frames\": " + jsonFrames(hidden[ti]) + "}"
                    + (t + 1 < targets ? ",\n" : "\n");
                if (!writeText(folders[f] / ("groundtruth_rect." + std::to_string(t + 1) + ".txt"),
                        truth[ti]))
                    return false;
            }
            m += "  ]\n}\n";
            // The same boxes as MOTChallenge ground truth, so that `chtbench --mot` scores the
            // scene's identities (ids are the targets' numbers).
            if (!writeText(folders[f] / "gt.txt", mot))
                return false;
        } else {
            const cht::synth::SceneTargetInfo &t = info.targets[f];
            m += "  \"target\": " + jsonString(t.name) + ",\n";
            m += "  \"target_description\": " + jsonString(t.description) + ",\n";
            m += "  \"hidden_frames\": " + jsonFrames(hidden[f]) + ",\n";
            m += "  \"absent_frames\": " + std::to_string(hidden[f].size()) + ",\n";
            const cht::Box &b = first[f];
            m += "  \"first_box\": [" + std::to_string(b.x + 1) + ", " + std::to_string(b.y + 1)
                + ", " + std::to_string(b.width) + ", " + std::to_string(b.height) + "]\n}\n";
            if (!writeText(folders[f] / "groundtruth_rect.txt", truth[f]))
                return false;
        }
        if (!writeText(folders[f] / "meta.json", m))
            return false;
        std::printf("%s: %d frames\n", folders[f].c_str(), frames);
    }
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    int width = 640, height = 480, frames = 150, targets = 3, seed = 1, noise = 6;
    std::string raw, otb;
    bool printRoi = false;
    int margin = 0;
    std::string sceneName, sceneOut, allOut, stillFile;
    bool listScenes = false, framesGiven = false;
    int stillFrame = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        bool ok = true;
        if (a == "--width")
            ok = intArg(i, argc, argv, &width);
        else if (a == "--height")
            ok = intArg(i, argc, argv, &height);
        else if (a == "--frames") {
            ok = intArg(i, argc, argv, &frames);
            framesGiven = true;
        } else if (a == "--scene" && i + 1 < argc)
            sceneName = argv[++i];
        else if (a == "--out" && i + 1 < argc)
            sceneOut = argv[++i];
        else if (a == "--scenes-all" && i + 1 < argc)
            allOut = argv[++i];
        else if (a == "--list-scenes")
            listScenes = true;
        else if (a == "--still" && i + 2 < argc) {
            ok = intArg(i, argc, argv, &stillFrame) && stillFrame >= 1;
            stillFile = argv[++i];
        } else if (a == "--targets")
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
    if (listScenes) {
        for (const std::string &name : cht::synth::Scene::names()) {
            auto scene = cht::synth::Scene::create(name);
            std::printf("%s:", name.c_str());
            for (const auto &t : scene->info().targets)
                std::printf(" %s", t.name.c_str());
            std::printf("\n");
        }
        return 0;
    }
    if (!sceneName.empty() || !allOut.empty()) {
        if (!sceneName.empty() && !allOut.empty()) {
            std::fprintf(stderr, "chtgen: give either --scene or --scenes-all\n");
            return 2;
        }
        if (!sceneName.empty() && sceneOut.empty() && stillFrame == 0) {
            std::fprintf(stderr, "chtgen: --scene needs --out DIR or --still F FILE\n");
            return 2;
        }
        if (framesGiven && frames < 1) {
            std::fprintf(stderr, "chtgen: --frames must be at least 1\n");
            return 2;
        }
        std::vector<std::string> names;
        if (!sceneName.empty()) {
            names.push_back(sceneName);
            if (!cht::synth::Scene::create(sceneName)) {
                std::string known;
                for (const std::string &n : cht::synth::Scene::names())
                    known += " " + n;
                std::fprintf(stderr, "chtgen: unknown scene \"%s\"; known:%s\n", sceneName.c_str(),
                    known.c_str());
                return 2;
            }
        } else
            names = cht::synth::Scene::names();
        if (!sceneName.empty() && sceneOut.empty()) {
            // Only the still: render that one frame.
            auto scene = cht::synth::Scene::create(sceneName, static_cast<std::uint32_t>(seed));
            if (stillFrame > scene->info().frames) {
                std::fprintf(stderr, "chtgen: %s has %d frames, no frame %d\n",
                    scene->info().name.c_str(), scene->info().frames, stillFrame);
                return 2;
            }
            std::vector<std::uint8_t> rgb;
            std::vector<cht::Box> boxes;
            scene->render(stillFrame - 1, rgb, boxes);
            return writeStill(toMat(rgb, scene->info()), boxes, stillFile) ? 0 : 1;
        }
        const fs::path dir = sceneName.empty() ? allOut : sceneOut;
        for (const std::string &name : names) {
            auto scene = cht::synth::Scene::create(name, static_cast<std::uint32_t>(seed));
            if (!writeScene(*scene, dir, framesGiven ? frames : 0, stillFrame, stillFile))
                return 1;
        }
        return 0;
    }
    if (!sceneOut.empty() || stillFrame > 0) {
        std::fprintf(stderr, "chtgen: --out and --still go with --scene\n");
        return 2;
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
