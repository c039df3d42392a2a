// SPDX-License-Identifier: LGPL-2.1-or-later
// closed-loop-sim: the paper's flight-control loop (section 8.2) in simulation. A virtual
// camera looks at a large generated scene in which a target moves; the frames go through a
// real pipeline, and the camera's pan and tilt follow either the tile bytes tileservo writes
// to a real pseudo-terminal, or the CAMERA_TRACKING_IMAGE_STATUS mavlinkcamera sends over
// loopback UDP, through a servo with a settable latency and rate limit. Open loop (no
// commands) shows what happens without it. Prints how often the target stayed in the central
// 3x3 tiles and writes the deviation per frame as CSV, and optionally a still with the overlay.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "chtmavlink.h"
#include "colorhisttrack/boxlist.h"
#include "colorhisttrack/tiles.h"
#include "synth.h"

namespace
{

namespace mav = chtmavlink;

constexpr int kViewW = 360, kViewH = 288; // PAL/4, as in the paper's control loop
constexpr int kSceneW = 3000, kSceneH = 2000;
constexpr int kTargetW = 36, kTargetH = 52;

enum class Mode { TileServo, Mavlink, Open };

struct Options {
    Mode mode = Mode::TileServo;
    int frames = 300;
    int fps = 25;
    int latency = 2; // frames between a command leaving the tracker and the servo acting
    double maxRate = 12.0; // pixels per frame the servo can turn the view at most
    double gain = 0.25; // tileservo: pixels per frame per pixel of (tile) deviation
    std::string csv;
    std::string still;
    int stillFrame = 150;
    std::string check; // "closed" or "open": exit 1 unless the loop behaved so
};

void usage()
{
    std::fprintf(stderr,
        "usage: closed-loop-sim [--mode tileservo|mavlink|open] [--frames N] [--fps F]\n"
        "                       [--latency FRAMES] [--max-rate PX] [--gain G] [--csv FILE]\n"
        "                       [--still FILE.png [--still-frame N]] [--check closed|open]\n"
        "  tileservo  pan/tilt follow the tile bytes tileservo writes to a real pty\n"
        "  mavlink    pan/tilt follow mavlinkcamera's CAMERA_TRACKING_IMAGE_STATUS (UDP)\n"
        "  open       no commands: the camera stays where it is\n");
}

bool parse(int argc, char **argv, Options &o)
{
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&](auto &out) {
            if (i + 1 >= argc)
                return false;
            char *end = nullptr;
            const double v = std::strtod(argv[++i], &end);
            if (*end != '\0' || !std::isfinite(v) || v < 0)
                return false;
            out = static_cast<std::remove_reference_t<decltype(out)>>(v);
            return true;
        };
        bool ok = true;
        if (a == "--mode" && i + 1 < argc) {
            const std::string m = argv[++i];
            ok = m == "tileservo" || m == "mavlink" || m == "open";
            o.mode = m == "mavlink" ? Mode::Mavlink : m == "open" ? Mode::Open : Mode::TileServo;
        } else if (a == "--frames")
            ok = next(o.frames) && o.frames >= 30;
        else if (a == "--fps")
            ok = next(o.fps) && o.fps >= 1;
        else if (a == "--latency")
            ok = next(o.latency);
        else if (a == "--max-rate")
            ok = next(o.maxRate);
        else if (a == "--gain")
            ok = next(o.gain);
        else if (a == "--still-frame")
            ok = next(o.stillFrame);
        else if (a == "--csv" && i + 1 < argc)
            o.csv = argv[++i];
        else if (a == "--still" && i + 1 < argc)
            o.still = argv[++i];
        else if (a == "--check" && i + 1 < argc) {
            o.check = argv[++i];
            ok = o.check == "closed" || o.check == "open";
        } else
            ok = false;
        if (!ok) {
            std::fprintf(stderr, "closed-loop-sim: bad argument \"%s\"\n", a.c_str());
            return false;
        }
    }
    return true;
}

// The target's centre in scene coordinates: a steady drift with two slow sways, so that the
// view must turn both ways; top speed about 3.7 px/frame across, 2.7 down.
void targetCentre(int n, double &x, double &y)
{
    const double pi = 3.14159265358979;
    x = 1200 + 2.0 * n + 40.0 * std::sin(2 * pi * n / 150.0);
    y = 800 + 1.0 * n + 30.0 * std::sin(2 * pi * n / 110.0);
}

// The large scene's background, made once by the sequence generator with no target in it.
std::vector<std::uint8_t> makeBackground()
{
    cht::synth::SequenceSpec spec;
    spec.width = kSceneW;
    spec.height = kSceneH;
    spec.frames = 1;
    spec.seed = 3;
    spec.noise = 0;
    spec.backgroundCell = 32;
    cht::synth::SequenceGenerator gen(spec);
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    return rgb;
}

// The camera's view: the scene window whose centre is (camX, camY), the target drawn in it
// (three bands of colour, as the generator draws its targets), and sensor noise.
void renderView(const std::vector<std::uint8_t> &scene, double camX, double camY, double tx,
    double ty, std::mt19937 &rng, std::vector<std::uint8_t> &out)
{
    out.assign(static_cast<std::size_t>(kViewW) * kViewH * 3, 0);
    const int ox = static_cast<int>(std::lround(camX)) - kViewW / 2;
    const int oy = static_cast<int>(std::lround(camY)) - kViewH / 2;
    for (int y = 0; y < kViewH; ++y) {
        const int sy = std::clamp(oy + y, 0, kSceneH - 1);
        for (int x = 0; x < kViewW; ++x) {
            const int sx = std::clamp(ox + x, 0, kSceneW - 1);
            std::memcpy(&out[(static_cast<std::size_t>(y) * kViewW + x) * 3],
                &scene[(static_cast<std::size_t>(sy) * kSceneW + sx) * 3], 3);
        }
    }
    const cht::synth::Rgb8 bands[] = {{210, 40, 40}, {245, 205, 40}, {40, 70, 210}};
    const int left = static_cast<int>(std::lround(tx - kTargetW / 2.0)) - ox;
    const int top = static_cast<int>(std::lround(ty - kTargetH / 2.0)) - oy;
    for (int y = std::max(0, top); y < std::min(kViewH, top + kTargetH); ++y) {
        const cht::synth::Rgb8 c = bands[std::min(2, (y - top) * 3 / kTargetH)];
        for (int x = std::max(0, left); x < std::min(kViewW, left + kTargetW); ++x) {
            std::uint8_t *p = &out[(static_cast<std::size_t>(y) * kViewW + x) * 3];
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
        }
    }
    std::uniform_int_distribution<int> noise(-5, 5);
    for (std::uint8_t &v : out)
        v = static_cast<std::uint8_t>(std::clamp(v + noise(rng), 0, 255));
}

// A loopback UDP ground station for the mavlink mode.
struct Station {
    int fd = -1;
    guint port = 0;
    guint cameraPort = 0;
    std::uint8_t seq = 0;
    mav::Parser parser;
    std::optional<mav::CameraTrackingImageStatus> status;
    std::optional<mav::CommandAck> ack;

    bool open()
    {
        fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (fd < 0 || bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0)
            return false;
        socklen_t l = sizeof a;
        getsockname(fd, reinterpret_cast<sockaddr *>(&a), &l);
        port = ntohs(a.sin_port);
        return true;
    }
    void send(const mav::CommandLong &c)
    {
        const auto f = mav::encodeFrame(seq++, 255, 190, mav::kMsgCommandLong, mav::pack(c));
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons(static_cast<std::uint16_t>(cameraPort));
        sendto(fd, f.data(), f.size(), 0, reinterpret_cast<sockaddr *>(&a), sizeof a);
    }
    // Reads what arrived within `ms`; returns true when a status came.
    bool poll(int ms)
    {
        bool gotStatus = false;
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, ms) <= 0)
            return false;
        std::uint8_t buf[2048];
        ssize_t n;
        while ((n = recv(fd, buf, sizeof buf, 0)) > 0)
            parser.feedDatagram(buf, static_cast<std::size_t>(n), [&](const mav::Frame &f) {
                if (f.messageId == mav::kMsgCameraTrackingImageStatus) {
                    status = mav::unpackCameraTrackingImageStatus(f.payload);
                    gotStatus = true;
                } else if (f.messageId == mav::kMsgCommandAck) {
                    ack = mav::unpackCommandAck(f.payload);
                }
            });
        return gotStatus;
    }
};

GstPadProbeReturn saveStill(GstPad *, GstPadProbeInfo *info, gpointer data)
{
    auto *o = static_cast<std::pair<const Options *, int *> *>(data);
    const int n = (*o->second)++;
    if (n != o->first->stillFrame)
        return GST_PAD_PROBE_OK;
    GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
    GstMapInfo map;
    if (gst_buffer_map(buf, &map, GST_MAP_READ)) {
        cv::Mat rgb(kViewH, kViewW, CV_8UC3, map.data);
        cv::Mat bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite(o->first->still, bgr);
        gst_buffer_unmap(buf, &map);
    }
    return GST_PAD_PROBE_OK;
}

bool busFailed(GstElement *pipeline)
{
    GstBus *bus = gst_element_get_bus(pipeline);
    bool failed = false;
    while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
        GError *err = nullptr;
        gst_message_parse_error(m, &err, nullptr);
        std::fprintf(stderr, "closed-loop-sim: pipeline error: %s\n", err->message);
        g_error_free(err);
        gst_message_unref(m);
        failed = true;
    }
    gst_object_unref(bus);
    return failed;
}

} // namespace

int main(int argc, char **argv)
{
    gst_init(&argc, &argv);
    Options o;
    if (!parse(argc, argv, o)) {
        usage();
        return 2;
    }
    const char *modeName = o.mode == Mode::Mavlink ? "mavlink"
        : o.mode == Mode::Open                     ? "open"
                                                   : "tileservo";

    int master = -1, slave = -1;
    char ptyName[128] = "";
    Station station;
    if (o.mode != Mode::Mavlink && openpty(&master, &slave, ptyName, nullptr, nullptr) != 0) {
        std::perror("closed-loop-sim: openpty");
        return 1;
    }
    if (o.mode == Mode::Mavlink && !station.open()) {
        std::perror("closed-loop-sim: UDP socket");
        return 1;
    }
    double tx, ty;
    targetCentre(0, tx, ty);
    const cht::Box start{static_cast<int>(std::lround(tx - kTargetW / 2.0)) - (1200 - kViewW / 2),
        static_cast<int>(std::lround(ty - kTargetH / 2.0)) - (800 - kViewH / 2), kTargetW,
        kTargetH};
    // The tracker's input is the camera; the overlay is what an operator sees.
    std::string launch = "appsrc name=src format=time ! colorhisttrack name=t ";
    if (o.mode == Mode::Mavlink)
        launch += "! mavlinkcamera bind-address=127.0.0.1 bind-port=0 remote-host=127.0.0.1 "
                  "remote-port="
            + std::to_string(station.port)
            + " status-rate=100 name=m ! weightoverlay draw-grid=true ! appsink name=out "
              "sync=false";
    else
        launch += "roi=\"" + cht::formatBoxList({start})
            + "\" ! weightoverlay draw-grid=true ! tileservo name=servo device=" + ptyName
            + " baud-rate=115200";
    GError *error = nullptr;
    GstElement *pipeline = gst_parse_launch(launch.c_str(), &error);
    if (!pipeline) {
        std::fprintf(stderr, "closed-loop-sim: %s\n", error->message);
        return 1;
    }
    GstElement *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
    const std::string caps = "video/x-raw,format=RGB,width=" + std::to_string(kViewW)
        + ",height=" + std::to_string(kViewH) + ",framerate=" + std::to_string(o.fps) + "/1";
    GstCaps *c = gst_caps_from_string(caps.c_str());
    gst_app_src_set_caps(GST_APP_SRC(src), c);
    gst_caps_unref(c);
    GstElement *sink = o.mode == Mode::Mavlink ? gst_bin_get_by_name(GST_BIN(pipeline), "out")
                                               : gst_bin_get_by_name(GST_BIN(pipeline), "servo");
    int probed = 0;
    std::pair<const Options *, int *> probeData{&o, &probed};
    if (!o.still.empty()) {
        GstPad *pad = gst_element_get_static_pad(sink, "sink");
        gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, saveStill, &probeData, nullptr);
        gst_object_unref(pad);
    }
    if (gst_element_set_state(pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE
        || busFailed(pipeline)) {
        std::fprintf(stderr, "closed-loop-sim: the pipeline does not start\n");
        return 1;
    }
    if (o.mode == Mode::Mavlink) {
        GstElement *m = gst_bin_get_by_name(GST_BIN(pipeline), "m");
        g_object_get(m, "bound-port", &station.cameraPort, nullptr);
        gst_object_unref(m);
    }

    const std::vector<std::uint8_t> scene = makeBackground();
    std::mt19937 rng(7);
    std::vector<std::uint8_t> view;
    double camX = 1200, camY = 800; // the view's centre in the scene
    const cht::ServoConfig servo; // 15x15 tiles, two's complement, as tileservo's defaults
    const double tileW = static_cast<double>(kViewW) / servo.grid.tilesX;
    const double tileH = static_cast<double>(kViewH) / servo.grid.tilesY;
    // Commands in flight to the servo: each frame's command acts `latency` frames later.
    std::deque<std::pair<double, double>> inFlight(static_cast<std::size_t>(o.latency), {0, 0});
    std::ofstream csv;
    if (!o.csv.empty()) {
        csv.open(o.csv);
        csv << "frame,mode,dx,dy,tile_dx,tile_dy,in_view,in_centre_3x3\n";
    }
    int counted = 0, central = 0, leftAt = -1;
    double sumDev = 0, maxDev = 0;
    bool tracking = o.mode != Mode::Mavlink;
    int commandSentAt = -1; // the frame TRACK_RECTANGLE was sent after (mavlink)
    for (int n = 0; n < o.frames; ++n) {
        targetCentre(n, tx, ty);
        renderView(scene, camX, camY, tx, ty, rng, view);
        GstBuffer *buf = gst_buffer_new_memdup(view.data(), view.size());
        GST_BUFFER_PTS(buf) = gst_util_uint64_scale(n, GST_SECOND, o.fps);
        GST_BUFFER_DURATION(buf) = gst_util_uint64_scale(1, GST_SECOND, o.fps);
        gst_app_src_push_buffer(GST_APP_SRC(src), buf);

        // Where the target really is in the view, and which tile that is.
        const double dx = tx - camX, dy = ty - camY;
        const bool inView = std::abs(dx) < kViewW / 2.0 && std::abs(dy) < kViewH / 2.0;
        const cht::Tile tile
            = cht::tileOf(dx + kViewW / 2.0, dy + kViewH / 2.0, kViewW, kViewH, servo.grid);
        const int tdx = cht::deviation(tile.column, servo.grid.tilesX);
        const int tdy = cht::deviation(tile.row, servo.grid.tilesY);
        const bool inCentre = inView && std::abs(tdx) <= 1 && std::abs(tdy) <= 1;
        if (!inView && leftAt < 0)
            leftAt = n;
        if (n >= o.fps) {
            ++counted;
            central += inCentre;
            const double dev = std::hypot(dx, dy);
            sumDev += dev;
            maxDev = std::max(maxDev, dev);
        }
        if (csv)
            csv << n << "," << modeName << "," << dx << "," << dy << "," << tdx << "," << tdy << ","
                << inView << "," << inCentre << "\n";

        // The command this frame produced: a velocity for the view, in pixels per frame.
        double vx = 0, vy = 0;
        if (o.mode == Mode::Mavlink) {
            GstSample *s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 5 * GST_SECOND);
            if (!s) {
                std::fprintf(stderr, "closed-loop-sim: frame %d did not come through\n", n);
                return 1;
            }
            gst_sample_unref(s);
            if (!tracking) {
                // The ground station picks the target in the first frame, as an operator would.
                // mavlinkcamera acks once colorhisttrack has started the target on a frame, so
                // the frames keep coming while it waits (a busy camera asks to try again).
                while (station.poll(0)) { }
                if (station.ack && station.ack->result == mav::Result::Accepted) {
                    tracking = true;
                } else if (station.ack && station.ack->result != mav::Result::TemporarilyRejected) {
                    std::fprintf(stderr, "closed-loop-sim: TRACK_RECTANGLE result %d\n",
                        static_cast<int>(station.ack->result));
                    return 1;
                } else if (commandSentAt >= 0 && !station.ack && n - commandSentAt > 50) {
                    std::fprintf(stderr, "closed-loop-sim: no ack for TRACK_RECTANGLE\n");
                    return 1;
                } else if (commandSentAt < 0 || station.ack) {
                    mav::CommandLong cmd;
                    cmd.command = mav::kCmdCameraTrackRectangle;
                    cmd.targetSystem = 1;
                    cmd.targetComponent = mav::kCompIdCamera;
                    cmd.param[0] = static_cast<float>(start.x) / kViewW;
                    cmd.param[1] = static_cast<float>(start.y) / kViewH;
                    cmd.param[2] = static_cast<float>(start.x + start.width) / kViewW;
                    cmd.param[3] = static_cast<float>(start.y + start.height) / kViewH;
                    station.ack.reset();
                    station.send(cmd);
                    commandSentAt = n;
                }
            } else {
                // A status sent after this frame went through reports this frame.
                while (station.poll(0)) { }
                station.status.reset();
                for (int i = 0; i < 50 && !station.poll(20);)
                    ++i;
                if (station.status && station.status->trackingStatus == mav::kTrackingActive) {
                    const double ex
                        = ((station.status->recTopX + station.status->recBottomX) / 2 - 0.5)
                        * kViewW;
                    const double ey
                        = ((station.status->recTopY + station.status->recBottomY) / 2 - 0.5)
                        * kViewH;
                    vx = o.gain * ex;
                    vy = o.gain * ey;
                }
            }
        } else {
            // tileservo writes one byte per frame (the centre byte while the target is lost).
            pollfd p{master, POLLIN, 0};
            std::uint8_t byte = 0;
            if (poll(&p, 1, 5000) <= 0 || read(master, &byte, 1) != 1 || busFailed(pipeline)) {
                std::fprintf(stderr, "closed-loop-sim: no tile byte for frame %d\n", n);
                return 1;
            }
            const int ndx = cht::decodeNibble(byte & 0x0F, servo.encoding);
            const int ndy = cht::decodeNibble(byte >> 4, servo.encoding);
            if (o.mode == Mode::TileServo) {
                // The paper: the farther the tile from the centre, the stronger the correction.
                vx = o.gain * ndx * tileW;
                vy = o.gain * ndy * tileH;
            }
        }
        inFlight.emplace_back(vx, vy);
        const auto [ax, ay] = inFlight.front();
        inFlight.pop_front();
        camX += std::clamp(ax, -o.maxRate, o.maxRate);
        camY += std::clamp(ay, -o.maxRate, o.maxRate);
    }
    gst_app_src_end_of_stream(GST_APP_SRC(src));
    GstBus *bus = gst_element_get_bus(pipeline);
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, 10 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    const bool failed = !msg || GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR;
    if (msg)
        gst_message_unref(msg);
    gst_object_unref(bus);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(sink);
    gst_object_unref(src);
    gst_object_unref(pipeline);
    if (master >= 0) {
        close(master);
        close(slave);
    }
    if (station.fd >= 0)
        close(station.fd);
    if (failed) {
        std::fprintf(stderr, "closed-loop-sim: the pipeline did not end cleanly\n");
        return 1;
    }

    const double share = counted ? 100.0 * central / counted : 0;
    std::printf("%s loop over %d frames (latency %d frames, max rate %.1f px/frame): target in "
                "the central 3x3 tiles on %.1f%% of the frames after the first second; deviation "
                "from the centre mean %.1f px, max %.1f px; ",
        modeName, o.frames, o.latency, o.maxRate, share, counted ? sumDev / counted : 0, maxDev);
    if (leftAt >= 0)
        std::printf("left the view at frame %d\n", leftAt);
    else
        std::printf("never left the view\n");
    if (o.check == "closed" && (share < 95.0 || leftAt >= 0)) {
        std::fprintf(stderr,
            "closed-loop-sim: FAIL: the closed loop kept the target in the "
            "centre on only %.1f%% of the frames (95%% needed)\n",
            share);
        return 1;
    }
    if (o.check == "open" && leftAt < 0) {
        std::fprintf(stderr,
            "closed-loop-sim: FAIL: without commands the target should leave "
            "the view\n");
        return 1;
    }
    return 0;
}
