// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack with live sources: QoS on by default for a live upstream (the user's `qos`
// wins), frames dropped by QoS before they are tracked, the time budget's round robin and its
// message, and a live 1280x720 pipeline whose lateness at the sink stays bounded.
#include <gst/app/gstappsink.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <numeric>

#include "colorhisttrack/boxlist.h"
#include "gsttest.h"
#include "pipelinetest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

GstHarness *makeHarness(const std::string &launch, int w = 320, int h = 240)
{
    GstHarness *harness = gst_harness_new_parse(launch.c_str());
    gst_harness_set_src_caps_str(harness, capsString(PixelFormat::RGB, w, h).c_str());
    return harness;
}

GstElement *trackerOf(GstHarness *h)
{
    if (GST_IS_BIN(h->element))
        return gst_bin_get_by_name(GST_BIN(h->element), "t");
    return GST_ELEMENT(gst_object_ref(h->element));
}

bool qosEnabled(GstElement *t)
{
    gboolean qos = FALSE;
    g_object_get(t, "qos", &qos, nullptr);
    return qos != FALSE;
}

// The per-frame colorhisttrack messages and the budget messages among `messages` (consumed):
// for each frame message the ids not skipped; the budget messages' structures (copies).
struct Seen {
    std::vector<std::vector<guint>> updated; // per frame message
    std::vector<GstStructure *> budget;
    int qos = 0; // QoS messages from the tracker
    ~Seen()
    {
        for (GstStructure *s : budget)
            gst_structure_free(s);
    }
};

void collect(std::vector<GstMessage *> messages, Seen &seen)
{
    for (GstMessage *m : messages) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_QOS)
            ++seen.qos;
        const GstStructure *s = gst_message_get_structure(m);
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT
            && gst_structure_has_name(s, "colorhisttrack")) {
            std::vector<guint> ids;
            const GValue *targets = gst_structure_get_value(s, "targets");
            for (guint i = 0; i < gst_value_list_get_size(targets); ++i) {
                const GstStructure *t
                    = gst_value_get_structure(gst_value_list_get_value(targets, i));
                gboolean skipped = TRUE;
                guint id = 0;
                EXPECT_TRUE(gst_structure_get_boolean(t, "skipped", &skipped));
                gst_structure_get_uint(t, "id", &id);
                if (!skipped)
                    ids.push_back(id);
            }
            seen.updated.push_back(ids);
        }
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT
            && gst_structure_has_name(s, "colorhisttrack-budget"))
            seen.budget.push_back(gst_structure_copy(s));
        gst_message_unref(m);
    }
}

std::string threeBoxes(const cht::synth::SequenceGenerator &gen)
{
    return cht::formatBoxList({gen.truth(0, 0), gen.truth(1, 0), gen.truth(2, 0)});
}

} // namespace

// The harness answers the latency query as a live source: the first buffer turns QoS on.
// Unset, `qos` follows liveness; set by the user (either way) it is never changed.
TEST(LiveQos, OnForALiveUpstreamUnlessTheUserSetIt)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 4, 1, 3));
    const std::string roi = " roi=\"" + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    for (const char *extra : {"", " qos=false", " qos=true"}) {
        GstHarness *h = makeHarness("colorhisttrack name=t" + roi + extra);
        GstElement *t = trackerOf(h);
        if (std::string(extra).empty()) {
            EXPECT_FALSE(qosEnabled(t)) << "before the first buffer";
        }
        for (int n = 0; n < 3; ++n)
            gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
        EXPECT_EQ(qosEnabled(t), std::string(extra) != " qos=false") << "with" << extra;
        gst_object_unref(t);
        gst_harness_teardown(h);
    }
}

// A QoS event from downstream (the sink saw a frame too late) makes basetransform drop the
// frames up to its earliest time before they are tracked, posting a QoS message each; the
// tracker sees the next frame as one where the target moved further, and keeps it.
TEST(LiveQos, FramesDroppedByQosAreNotTrackedAndTheTargetIsKept)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 20, 1, 7);
    spec.targets[0].vx = 3.0;
    spec.targets[0].vy = 1.0;
    cht::synth::SequenceGenerator gen(spec);
    for (const bool qos : {true, false}) {
        const std::string launch = std::string("colorhisttrack name=t search-radius=40")
            + (qos ? "" : " qos=false") + " roi=\"" + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
        GstHarness *h = makeHarness(launch);
        GstElement *t = trackerOf(h);
        BusWatch bus(t);
        int received = 0;
        for (int n = 0; n < 20; ++n) {
            if (n == 6) {
                // Frame 5 (running time 5/25 s) was 4 frames late: earliest time = frame 9.
                const GstClockTime ts = gst_util_uint64_scale(5, GST_SECOND, 25);
                ASSERT_TRUE(gst_harness_push_upstream_event(
                    h, gst_event_new_qos(GST_QOS_TYPE_UNDERFLOW, 0.5, 4 * GST_SECOND / 25, ts)));
            }
            ASSERT_EQ(gst_harness_push(h, frameBuffer(gen, n, PixelFormat::RGB)), GST_FLOW_OK);
            while (GstBuffer *out = gst_harness_try_pull(h)) {
                ++received;
                const auto rois = roisOf(out);
                const int frame
                    = static_cast<int>(gst_util_uint64_scale(GST_BUFFER_PTS(out), 25, GST_SECOND));
                ASSERT_EQ(rois.size(), 1u) << "frame " << frame;
                EXPECT_GT(cht::overlap(rois[0].box, gen.truth(0, frame)), 0.5) << "frame " << frame;
                gst_buffer_unref(out);
            }
        }
        Seen seen;
        collect(bus.drain(), seen);
        // With QoS frames 6..9 are dropped (running time <= earliest time), a QoS message each.
        EXPECT_EQ(received, qos ? 16 : 20);
        EXPECT_EQ(seen.qos, qos ? 4 : 0);
        EXPECT_EQ(seen.updated.size(), static_cast<std::size_t>(received));
        gst_object_unref(t);
        gst_harness_teardown(h);
    }
}

// One thread and a budget of 1 us: after the first target in line the budget is always spent,
// so each frame searches exactly one target, in turn (1, 2, 3, 1, ...), the others keep their
// box. The budget message comes at the first cut frame and then once per second of running
// time (frames at 25 fps): frames 1 and 26 of 30.
TEST(TimeBudget, SkipsInRoundRobinAndSaysSoOnceASecond)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 31, 3, 5));
    const std::string launch
        = "colorhisttrack name=t threads=1 time-budget=0.001 roi=\"" + threeBoxes(gen) + "\"";
    GstHarness *h = makeHarness(launch);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    gdouble budget = 0;
    g_object_get(t, "time-budget", &budget, nullptr);
    EXPECT_DOUBLE_EQ(budget, 0.001);
    for (int n = 0; n < 30; ++n)
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    Seen seen;
    collect(bus.drain(), seen);
    ASSERT_EQ(seen.updated.size(), 30u);
    EXPECT_EQ(seen.updated[0], (std::vector<guint>{1, 2, 3})); // just started: reported as they are
    for (int n = 1; n < 30; ++n)
        EXPECT_EQ(seen.updated[n], (std::vector<guint>{static_cast<guint>((n - 1) % 3 + 1)}))
            << "frame " << n;
    ASSERT_EQ(seen.budget.size(), 2u);
    guint updated = 0, skipped = 0, cut = 0;
    guint64 runningTime = 0, total = 0;
    gdouble spent = -1;
    EXPECT_TRUE(gst_structure_get_uint(seen.budget[0], "updated", &updated));
    EXPECT_TRUE(gst_structure_get_uint(seen.budget[0], "skipped", &skipped));
    EXPECT_TRUE(gst_structure_get_uint(seen.budget[0], "frames-cut", &cut));
    EXPECT_TRUE(gst_structure_get_double(seen.budget[0], "spent", &spent));
    EXPECT_TRUE(gst_structure_get_double(seen.budget[0], "budget", &budget));
    EXPECT_TRUE(gst_structure_get_uint64(seen.budget[0], "running-time", &runningTime));
    EXPECT_EQ(updated, 1u);
    EXPECT_EQ(skipped, 2u);
    EXPECT_EQ(cut, 1u);
    EXPECT_GT(spent, 0.0);
    EXPECT_DOUBLE_EQ(budget, 0.001);
    EXPECT_EQ(runningTime, GST_SECOND / 25); // frame 1
    EXPECT_TRUE(gst_structure_get_uint(seen.budget[1], "frames-cut", &cut));
    EXPECT_TRUE(gst_structure_get_uint64(seen.budget[1], "running-time", &runningTime));
    EXPECT_TRUE(gst_structure_get_uint64(seen.budget[1], "total-frames-cut", &total));
    EXPECT_EQ(cut, 25u); // frames 2..26
    EXPECT_EQ(total, 26u);
    EXPECT_EQ(runningTime, 26 * GST_SECOND / 25);

    // Budget off while playing: every target is searched again, no more budget messages.
    g_object_set(t, "time-budget", 0.0, nullptr);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 30, PixelFormat::RGB)));
    Seen after;
    collect(bus.drain(), after);
    ASSERT_EQ(after.updated.size(), 1u);
    EXPECT_EQ(after.updated[0], (std::vector<guint>{1, 2, 3}));
    EXPECT_TRUE(after.budget.empty());
    gst_object_unref(t);
    gst_harness_teardown(h);
}

namespace
{

// Lateness of each buffer reaching the sink: the clock's running time at its arrival minus
// the buffer's running time (so it includes the source's one-frame latency), in seconds, with
// the arrival's seconds since the first buffer.
struct LatenessProbe {
    std::mutex mutex;
    std::vector<std::pair<double, double>> samples; // (seconds since the first, lateness)
    GstClockTime first = GST_CLOCK_TIME_NONE;

    static GstPadProbeReturn onBuffer(GstPad *pad, GstPadProbeInfo *info, gpointer data)
    {
        auto *self = static_cast<LatenessProbe *>(data);
        GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
        GstElement *sink = gst_pad_get_parent_element(pad);
        GstClock *clock = sink ? gst_element_get_clock(sink) : nullptr;
        GstEvent *segEvent = gst_pad_get_sticky_event(pad, GST_EVENT_SEGMENT, 0);
        if (clock && segEvent) {
            const GstSegment *segment = nullptr;
            gst_event_parse_segment(segEvent, &segment);
            const GstClockTime now = gst_clock_get_time(clock) - gst_element_get_base_time(sink);
            const GstClockTime rt
                = gst_segment_to_running_time(segment, GST_FORMAT_TIME, GST_BUFFER_PTS(buf));
            std::lock_guard<std::mutex> lock(self->mutex);
            if (!GST_CLOCK_TIME_IS_VALID(self->first))
                self->first = now;
            self->samples.emplace_back(static_cast<double>(now - self->first) / GST_SECOND,
                static_cast<double>(GST_CLOCK_DIFF(rt, now)) / GST_SECOND);
        }
        if (segEvent)
            gst_event_unref(segEvent);
        if (clock)
            gst_object_unref(clock);
        if (sink)
            gst_object_unref(sink);
        return GST_PAD_PROBE_OK;
    }
};

struct LiveRun {
    std::vector<std::pair<double, double>> samples;
    int frames = 0; // reached the sink
    int qosMessages = 0; // from colorhisttrack
    int budgetMessages = 0;
    bool qos = false; // colorhisttrack's qos after the run
    guint lastUpdated = 0, lastSkipped = 0; // in the last budget message
    // Largest lateness of the samples that arrived in [from, to) seconds.
    double maxIn(double from, double to) const
    {
        double m = 0;
        for (const auto &s : samples)
            if (s.first >= from && s.first < to)
                m = std::max(m, s.second);
        return m;
    }
    // Mean lateness of the samples that arrived in [from, to) seconds (0 without any).
    double meanIn(double from, double to) const
    {
        double sum = 0;
        int n = 0;
        for (const auto &s : samples)
            if (s.first >= from && s.first < to) {
                sum += s.second;
                ++n;
            }
        return n ? sum / n : 0.0;
    }
    double duration() const { return samples.empty() ? 0 : samples.back().first; }
};

// Without the template and with a radius of 32 a frame costs two to three frame times here
// (the issue measured 63 ms with its settings): the element cannot keep up without help.
constexpr const char *kHeavy = "template=false search-radius=32";

// 200 targets, 1280x720 at `fps` (30) from a live videotestsrc, `seconds` of stream (or
// `frames` frames when set), appsink synchronised with QoS events on (as video sinks have by
// default).
LiveRun runLive(const std::string &trackerOptions, int seconds, const char *base = kHeavy,
    int fps = 30, int frames = 0)
{
    std::string roi;
    for (int i = 0; i < 200; ++i)
        roi += (i ? ";" : "") + std::to_string(20 + (i % 20) * 62) + ","
            + std::to_string(20 + (i / 20) * 68) + ",30,30";
    const std::string launch = "videotestsrc is-live=true pattern=ball num-buffers="
        + std::to_string(frames > 0 ? frames : seconds * fps)
        + " ! video/x-raw,format=RGB,width=1280,height=720,framerate=" + std::to_string(fps)
        + "/1"
          " ! colorhisttrack name=t updates=none "
        + base + " roi=\"" + roi + "\" " + trackerOptions
        + " ! appsink name=sink sync=true qos=true max-buffers=4 emit-signals=false";
    LiveRun run;
    AppSinkPipeline p(launch);
    if (!p.ok())
        return run;
    LatenessProbe probe;
    GstElement *sink = p.get("sink");
    GstPad *pad = gst_element_get_static_pad(sink, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, &LatenessProbe::onBuffer, &probe, nullptr);
    gst_object_unref(pad);
    gst_object_unref(sink);
    if (!p.play())
        return run;
    while (GstSample *s = p.pull(30 * GST_SECOND)) {
        ++run.frames;
        gst_sample_unref(s);
    }
    GstElement *t = p.get("t");
    for (GstMessage *m :
        p.messages(static_cast<GstMessageType>(GST_MESSAGE_QOS | GST_MESSAGE_ELEMENT))) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_QOS && GST_MESSAGE_SRC(m) == GST_OBJECT(t))
            ++run.qosMessages;
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT
            && gst_structure_has_name(gst_message_get_structure(m), "colorhisttrack-budget")) {
            ++run.budgetMessages;
            gst_structure_get_uint(gst_message_get_structure(m), "updated", &run.lastUpdated);
            gst_structure_get_uint(gst_message_get_structure(m), "skipped", &run.lastSkipped);
        }
        gst_message_unref(m);
    }
    run.qos = qosEnabled(t);
    gst_object_unref(t);
    p.setState(GST_STATE_NULL);
    std::lock_guard<std::mutex> lock(probe.mutex);
    run.samples = probe.samples;
    return run;
}

void printRun(const char *name, const LiveRun &run)
{
    std::printf("%-26s frames at the sink %3d, qos messages %3d, budget messages %2d (last: %u "
                "updated, %u skipped)\n  largest lateness per second:",
        name, run.frames, run.qosMessages, run.budgetMessages, run.lastUpdated, run.lastSkipped);
    for (int s = 0; s < static_cast<int>(run.duration()) + 1; ++s)
        std::printf(" %.3f", run.maxIn(s, s + 1));
    std::printf("\n  mean lateness per second:   ");
    for (int s = 0; s < static_cast<int>(run.duration()) + 1; ++s)
        std::printf(" %.3f", run.meanIn(s, s + 1));
    std::printf("\n");
    std::fflush(stdout);
}

bool slowedDown()
{
    const char *s = g_getenv("CHT_TEST_SLOWDOWN");
    return s && atoi(s) > 1;
}

// Bounded and not growing, with bounds generous enough for a loaded 2-core machine (where a
// frame may take several times as long) but not for a pipeline that falls behind (both off, the
// lateness passes 2 s after 3 s of stream on an idle machine and sooner on a loaded one):
// after the first second (which holds the start: 200 models learned) no frame is 2 s late,
// and the last second is on average no later than the second one plus half a second.
void expectBounded(const LiveRun &run)
{
    ASSERT_GT(run.samples.size(), 10u);
    const double end = run.duration();
    EXPECT_GT(end, 4.0) << "the run ended early";
    EXPECT_LT(run.maxIn(1, end + 1), 2.0);
    EXPECT_LE(run.meanIn(end - 1, end + 1), run.meanIn(1, 2) + 0.5);
}

} // namespace

// The feature under test is that lateness stays bounded, so nothing here asserts speed (see
// expectBounded); both off is measured and printed only.
class LiveLateness : public testing::Test
{
protected:
    void SetUp() override
    {
        if (slowedDown())
            GTEST_SKIP() << "CHT_TEST_SLOWDOWN is set (sanitizer or valgrind build): live "
                            "lateness is measured only at full speed";
    }
};

TEST_F(LiveLateness, QosOnByDefaultKeepsLatenessBounded)
{
    const LiveRun run = runLive("", 5);
    printRun("qos (default)", run);
    EXPECT_TRUE(run.qos);
    expectBounded(run);
}

// The budget alone bounds the tracker's time, not the machine's: it has no way to catch up on
// a delay from elsewhere except the slack it leaves, so the budget here is small (5 ms of the
// 33 ms frame) and one thread does not wait for a worker the loaded machine has descheduled.
TEST_F(LiveLateness, TimeBudgetAloneKeepsLatenessBounded)
{
    const LiveRun run = runLive("qos=false threads=1 time-budget=5", 5);
    printRun("time-budget=5 qos=off", run);
    EXPECT_FALSE(run.qos);
    EXPECT_EQ(run.qosMessages, 0);
    EXPECT_EQ(run.frames, 150); // nothing dropped
    EXPECT_GE(run.budgetMessages, 1);
    EXPECT_LE(run.budgetMessages, 7); // at most one a second (plus the first)
    expectBounded(run);
}

// Both, as the cookbook's live line: the budget keeps the element on time, QoS the rest.
TEST_F(LiveLateness, QosAndTimeBudgetKeepLatenessBounded)
{
    const LiveRun run = runLive("time-budget=20", 5);
    printRun("qos (default) budget=20", run);
    EXPECT_TRUE(run.qos);
    EXPECT_GE(run.budgetMessages, 1);
    expectBounded(run);
}

// Without QoS or a budget each frame waits for the last, so the lateness grows by about
// (frame cost - frame time) per frame and nothing is dropped. A source of 1000 frames a second
// makes that so on any machine (no machine tracks 200 targets at 1280x720 in a millisecond):
// the last of 40 frames is later than the first by at least 20 frame times.
TEST_F(LiveLateness, BothOffFallsBehind)
{
    const LiveRun run = runLive("qos=false", 0, kHeavy, 1000, 40);
    printRun("qos=off, no budget", run);
    EXPECT_EQ(run.qosMessages, 0);
    EXPECT_EQ(run.frames, 40); // nothing dropped
    ASSERT_EQ(run.samples.size(), 40u);
    EXPECT_GT(run.samples.back().second - run.samples.front().second, 0.020);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    testing::UnitTest::GetInstance()->listeners().Append(new Deadline(120));
    return RUN_ALL_TESTS();
}
