// SPDX-License-Identifier: LGPL-2.1-or-later
// Stress: a state-change storm (NULL <-> PLAYING many times while frames flow and another
// thread changes settings and targets), caps and format changes mid-stream, and flushing
// seeks under the same load. Each test has a deadline that aborts the binary on a deadlock.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>

#include "colorhisttrack/boxlist.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;

namespace
{

// What the running test has got to (a cycle or seek number), for the deadline's message.
std::atomic<int> progress{0};

// Aborts the whole binary when a test runs past its deadline: a deadlock must be a failure
// with a message, not a CI job that hangs. Sanitizers and valgrind stretch the time with
// CHT_TEST_SLOWDOWN (a factor).
class StressDeadline
{
public:
    explicit StressDeadline(int seconds)
        : watchdog_([this, seconds] {
            std::unique_lock<std::mutex> lock(mutex_);
            const auto limit = std::chrono::seconds(seconds * slowdown());
            if (!cv_.wait_for(lock, limit, [this] { return done_; })) {
                std::fprintf(stderr,
                    "DEADLINE: %s.%s still running after %d s, at step %d: deadlock?\n",
                    testing::UnitTest::GetInstance()->current_test_info()->test_suite_name(),
                    testing::UnitTest::GetInstance()->current_test_info()->name(),
                    seconds * slowdown(), progress.load());
                std::abort();
            }
        })
    {
    }
    ~StressDeadline()
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            done_ = true;
        }
        cv_.notify_all();
        watchdog_.join();
    }

    static int slowdown()
    {
        const char *s = g_getenv("CHT_TEST_SLOWDOWN");
        return s && atoi(s) > 0 ? atoi(s) : 1;
    }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    bool done_ = false;
    std::thread watchdog_; // last: starts once the members above exist
};

// How many NULL <-> PLAYING cycles the storm makes (1,000 unless CHT_STRESS_CYCLES says).
int stormCycles()
{
    const char *s = g_getenv("CHT_STRESS_CYCLES");
    return s && atoi(s) > 0 ? atoi(s) : 1000;
}

// Fails the test on every ERROR message on `bus` (warnings are expected: settings that the
// element refuses mid-stream).
void expectNoErrors(GstBus *bus, const std::string &where)
{
    while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
        GError *err = nullptr;
        gchar *debug = nullptr;
        gst_message_parse_error(m, &err, &debug);
        ADD_FAILURE() << where << ": " << err->message << " / " << (debug ? debug : "");
        g_error_free(err);
        g_free(debug);
        gst_message_unref(m);
    }
}

// An application thread that changes settings and targets as fast as it can, until stopped.
class SettingsChanger
{
public:
    explicit SettingsChanger(GstElement *tracker)
        : thread_([this, tracker] {
            int i = 0;
            while (!stop_.load()) {
                g_object_set(tracker, "search-radius", 4 + (i % 4) * 6, "color-bits", 3 + (i % 3),
                    "method", i % 3, "threads", 1u + i % 3, "adapt-size", (i % 5) == 0,
                    "lost-threshold", 0.1 * (i % 3), nullptr);
                guint id = 0;
                g_signal_emit_by_name(tracker, "add-target", 10 + i % 40, 10 + i % 30, 16, 16, &id);
                gboolean removed = FALSE;
                if (i % 2)
                    g_signal_emit_by_name(tracker, "remove-target", id, &removed);
                if (i % 11 == 0)
                    g_object_set(tracker, "roi", "20,20,24,24;80,50,20,30", nullptr);
                if (i % 37 == 0)
                    g_signal_emit_by_name(tracker, "clear-targets");
                guint count = 0;
                g_object_get(tracker, "target-count", &count, nullptr);
                ++i;
                changes_ = i;
                g_usleep(200);
            }
        })
    {
    }
    ~SettingsChanger() { stop(); }
    void stop()
    {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }
    int changes() const { return changes_.load(); }

private:
    std::atomic<bool> stop_{false};
    std::atomic<int> changes_{0};
    std::thread thread_;
};

GstPadProbeReturn countBuffer(GstPad *, GstPadProbeInfo *, gpointer counter)
{
    static_cast<std::atomic<int> *>(counter)->fetch_add(1);
    return GST_PAD_PROBE_OK;
}

bool waitFor(const std::atomic<int> &counter, int atLeast, int ms)
{
    for (int waited = 0; counter.load() < atLeast; waited += 1) {
        if (waited >= ms * StressDeadline::slowdown())
            return false;
        g_usleep(1000);
    }
    return true;
}

GstStateChangeReturn settle(GstElement *pipeline)
{
    return gst_element_get_state(
        pipeline, nullptr, nullptr, 10 * GST_SECOND * StressDeadline::slowdown());
}

} // namespace

TEST(Stress, StateChangeStormWhileFramesFlowAndSettingsChange)
{
    const int cycles = stormCycles();
    progress = 0;
    StressDeadline deadline(60 + cycles / 4);
    GstElement *pipeline = gst_parse_launch(
        "videotestsrc pattern=smpte ! video/x-raw,format=RGB,width=160,height=120,framerate=25/1 "
        "! colorhisttrack name=t threads=2 roi=\"20,20,24,24;80,50,20,30\" ! fakesink name=sink "
        "sync=false",
        nullptr);
    ASSERT_NE(pipeline, nullptr);
    GstElement *tracker = gst_bin_get_by_name(GST_BIN(pipeline), "t");
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    GstPad *pad = gst_element_get_static_pad(sink, "sink");
    std::atomic<int> buffers{0};
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, countBuffer, &buffers, nullptr);
    GstBus *bus = gst_element_get_bus(pipeline);

    SettingsChanger changer(tracker);
    int cyclesWithFrames = 0;
    for (int c = 0; c < cycles; ++c) {
        progress = c;
        ASSERT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE)
            << "cycle " << c;
        // Half the cycles wait for frames to pass; the others stop at once, wherever the
        // streaming thread is (in the middle of a frame, a caps event or the preroll).
        if (c % 2 == 0) {
            ASSERT_EQ(settle(pipeline), GST_STATE_CHANGE_SUCCESS) << "cycle " << c;
            const int before = buffers.load();
            ASSERT_TRUE(waitFor(buffers, before + 2, 5000)) << "no frames in cycle " << c;
            ++cyclesWithFrames;
        }
        if (c % 10 == 5) { // through PAUSED and back now and then
            gst_element_set_state(pipeline, GST_STATE_PAUSED);
            gst_element_set_state(pipeline, GST_STATE_PLAYING);
        }
        ASSERT_EQ(gst_element_set_state(pipeline, GST_STATE_NULL), GST_STATE_CHANGE_SUCCESS)
            << "cycle " << c;
        expectNoErrors(bus, "cycle " + std::to_string(c));
    }
    changer.stop();
    EXPECT_EQ(cyclesWithFrames, (cycles + 1) / 2);
    EXPECT_GT(changer.changes(), 0);

    // One more cycle takes whatever the changer queued last; then a restart starts the roi
    // targets anew, ids from 1 (docs/lifecycle.md, "Seeks, flushes, EOS and restarts").
    ASSERT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
    ASSERT_TRUE(waitFor(buffers, buffers.load() + 2, 5000));
    gst_element_set_state(pipeline, GST_STATE_NULL);
    g_object_set(tracker, "roi", "20,20,24,24", "lost-threshold", 0.0, nullptr);
    std::set<int> ids;
    std::mutex idsMutex;
    struct Ctx {
        std::set<int> *ids;
        std::mutex *mutex;
    } ctx{&ids, &idsMutex};
    gst_pad_add_probe(
        pad, GST_PAD_PROBE_TYPE_BUFFER,
        [](GstPad *, GstPadProbeInfo *info, gpointer data) {
            auto *ctx = static_cast<Ctx *>(data);
            std::lock_guard<std::mutex> lock(*ctx->mutex);
            for (const Roi &r : roisOf(GST_PAD_PROBE_INFO_BUFFER(info)))
                ctx->ids->insert(r.id);
            return GST_PAD_PROBE_OK;
        },
        &ctx, nullptr);
    const int before = buffers.load();
    ASSERT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
    ASSERT_TRUE(waitFor(buffers, before + 5, 5000));
    gst_element_set_state(pipeline, GST_STATE_NULL);
    expectNoErrors(bus, "after the storm");
    EXPECT_EQ(ids, std::set<int>{1});

    gst_object_unref(bus);
    gst_object_unref(pad);
    gst_object_unref(sink);
    gst_object_unref(tracker);
    gst_object_unref(pipeline);
}

namespace
{

struct Format {
    cht::PixelFormat format;
    int width;
    int height;
};

} // namespace

TEST(Stress, CapsAndFormatChangesMidStream)
{
    progress = 0;
    StressDeadline deadline(120);
    // Losing is off, so that each target has ROI meta in every frame whatever the new
    // format makes of its colours; what is checked is that ids survive every change
    // (docs/lifecycle.md, "Caps and resolution changes").
    GstElement *pipeline = gst_parse_launch(
        "appsrc name=src format=time ! colorhisttrack name=t lost-threshold=0 search-radius=8 "
        "roi=\"40,40,32,32;160,100,40,40\" ! appsink name=sink sync=false",
        nullptr);
    ASSERT_NE(pipeline, nullptr);
    GstElement *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    GstElement *tracker = gst_bin_get_by_name(GST_BIN(pipeline), "t");
    GstBus *bus = gst_element_get_bus(pipeline);
    ASSERT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);

    const Format steps[] = {{cht::PixelFormat::RGB, 320, 240}, {cht::PixelFormat::I420, 320, 240},
        {cht::PixelFormat::NV12, 640, 480}, {cht::PixelFormat::GRAY8, 640, 480},
        {cht::PixelFormat::BGRx, 320, 240}, {cht::PixelFormat::RGB, 352, 288},
        {cht::PixelFormat::ABGR, 320, 240}, {cht::PixelFormat::I420, 322, 242},
        {cht::PixelFormat::RGB, 320, 240}};
    SettingsChanger *changer = nullptr;
    int frame = 0;
    for (int round = 0; round < 3; ++round) {
        for (const Format &f : steps) {
            cht::synth::SequenceGenerator gen(
                cht::synth::defaultScene(f.width, f.height, 4, 2, 5 + round));
            GstCaps *caps = gst_caps_from_string(capsString(f.format, f.width, f.height).c_str());
            gst_app_src_set_caps(GST_APP_SRC(src), caps);
            gst_caps_unref(caps);
            for (int n = 0; n < 4; ++n, ++frame) {
                progress = frame;
                GstBuffer *buf = frameBuffer(gen, n, f.format);
                GST_BUFFER_PTS(buf) = gst_util_uint64_scale(frame, GST_SECOND, 25);
                ASSERT_EQ(gst_app_src_push_buffer(GST_APP_SRC(src), buf), GST_FLOW_OK);
                GstSample *sample = gst_app_sink_try_pull_sample(
                    GST_APP_SINK(sink), 10 * GST_SECOND * StressDeadline::slowdown());
                expectNoErrors(bus, "frame " + std::to_string(frame));
                ASSERT_NE(sample, nullptr) << "frame " << frame << " did not come out";
                const GstStructure *s = gst_caps_get_structure(gst_sample_get_caps(sample), 0);
                EXPECT_STREQ(gst_structure_get_string(s, "format"), gstFormatName(f.format));
                if (!changer) {
                    std::set<int> ids;
                    for (const Roi &r : roisOf(gst_sample_get_buffer(sample))) {
                        ids.insert(r.id);
                        EXPECT_TRUE(cht::contains(Box{0, 0, f.width, f.height}, r.box))
                            << "frame " << frame;
                    }
                    EXPECT_EQ(ids, (std::set<int>{1, 2}))
                        << "frame " << frame << " in " << gstFormatName(f.format) << " " << f.width
                        << "x" << f.height;
                } else {
                    for (const Roi &r : roisOf(gst_sample_get_buffer(sample)))
                        EXPECT_TRUE(cht::contains(Box{0, 0, f.width, f.height}, r.box))
                            << "frame " << frame;
                }
                gst_sample_unref(sample);
            }
        }
        // The last round changes caps while another thread changes settings and targets.
        if (round == 1)
            changer = new SettingsChanger(tracker);
    }
    delete changer;
    gst_app_src_end_of_stream(GST_APP_SRC(src));
    GstMessage *eos = gst_bus_timed_pop_filtered(bus, 10 * GST_SECOND * StressDeadline::slowdown(),
        static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    ASSERT_NE(eos, nullptr);
    EXPECT_EQ(GST_MESSAGE_TYPE(eos), GST_MESSAGE_EOS);
    gst_message_unref(eos);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(tracker);
    gst_object_unref(sink);
    gst_object_unref(src);
    gst_object_unref(pipeline);
}

TEST(Stress, FlushingSeeksWhileSettingsChange)
{
    progress = 0;
    StressDeadline deadline(120);
    // videotestsrc is seekable to any frame; every flushing seek must be followed by the
    // frame sought, with the targets and their ids kept (docs/lifecycle.md). Nothing may lose
    // them: not the confidence (lost-threshold=0), nor the exit test (border-exit=0; the
    // second box, on the black background, drifts to the frame's edge).
    GstElement *pipeline
        = gst_parse_launch("videotestsrc pattern=ball num-buffers=100000 "
                           "! video/x-raw,format=I420,width=320,height=240,framerate=25/1 "
                           "! colorhisttrack name=t lost-threshold=0 border-exit=0 search-radius=8 "
                           "roi=\"140,100,40,40;20,20,30,30\" "
                           "! appsink name=sink sync=false max-buffers=2",
            nullptr);
    ASSERT_NE(pipeline, nullptr);
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    GstElement *tracker = gst_bin_get_by_name(GST_BIN(pipeline), "t");
    GstBus *bus = gst_element_get_bus(pipeline);
    ASSERT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
    ASSERT_EQ(settle(pipeline), GST_STATE_CHANGE_SUCCESS);

    // Seeks first without, then with a thread changing settings (whose targets come and go,
    // so ids are only checked in the first half).
    SettingsChanger *changer = nullptr;
    GRand *rand = g_rand_new_with_seed(12);
    constexpr int kSeeks = 200;
    for (int i = 0; i < kSeeks; ++i) {
        progress = i;
        if (i == kSeeks / 2)
            changer = new SettingsChanger(tracker);
        const int target = g_rand_int_range(rand, 0, 5000);
        const GstClockTime position = gst_util_uint64_scale(target, GST_SECOND, 25);
        ASSERT_TRUE(gst_element_seek_simple(pipeline, GST_FORMAT_TIME,
            static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH | GST_SEEK_FLAG_ACCURATE), position))
            << "seek " << i;
        // Frames queued before the flush are gone; the first one pulled is the one sought.
        GstSample *sample = gst_app_sink_try_pull_sample(
            GST_APP_SINK(sink), 10 * GST_SECOND * StressDeadline::slowdown());
        expectNoErrors(bus, "seek " + std::to_string(i));
        ASSERT_NE(sample, nullptr) << "no frame after seek " << i;
        GstBuffer *buf = gst_sample_get_buffer(sample);
        EXPECT_EQ(GST_BUFFER_PTS(buf), position) << "seek " << i;
        if (!changer) {
            std::set<int> ids;
            for (const Roi &r : roisOf(buf))
                ids.insert(r.id);
            EXPECT_EQ(ids, (std::set<int>{1, 2})) << "seek " << i;
        }
        gst_sample_unref(sample);
        // A few frames flow between seeks.
        for (int n = 0; n < i % 4; ++n) {
            GstSample *more = gst_app_sink_try_pull_sample(
                GST_APP_SINK(sink), 10 * GST_SECOND * StressDeadline::slowdown());
            ASSERT_NE(more, nullptr);
            gst_sample_unref(more);
        }
    }
    delete changer;
    g_rand_free(rand);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    expectNoErrors(bus, "end");
    gst_object_unref(bus);
    gst_object_unref(tracker);
    gst_object_unref(sink);
    gst_object_unref(pipeline);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
