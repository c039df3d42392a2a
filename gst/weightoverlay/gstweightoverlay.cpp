// SPDX-License-Identifier: LGPL-2.1-or-later
// The weightoverlay element: draws the colour-fingerprint view (paper Fig. 2), the target
// boxes with id and confidence, and the servo tile grid (Fig. 7) from buffer metadata.

/**
 * SECTION:element-weightoverlay
 * @title: weightoverlay
 *
 * Shows what the tracker "thinks" the object is: inside each target's box (or its search
 * area, or the whole frame) every pixel is replaced by the weight its colour has in the
 * target's fingerprint, as a grey value: dark for colours of the background, bright for the
 * object's characteristic colours. Boxes are drawn with the target's id and confidence in a
 * colour per id; the 15 x 15 tile grid of `tileservo` can be drawn with the target's tile.
 *
 * Boxes come from #GstVideoRegionOfInterestMeta, so the element also annotates the output of
 * other trackers (`cvtracker`) or detectors; the weight view needs the fingerprint meta of
 * `colorhisttrack`.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball num-buffers=30 !
 * video/x-raw,format=I420,width=320,height=240 ! colorhisttrack roi="150,110,30,30" ! weightoverlay
 * draw-grid=true ! fakesink
 * ]|
 *
 * Since: 0.1
 */

#include "gstweightoverlay.h"

#include <gst/video/gstvideofilter.h>
#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "chtenumtype.h"
#include "chtproperty.h"
#include "chtroiwalk.h"
#include "colorhisttrack/quantize.h"
#include "colorhisttrack/tiles.h"
#include "gstchtfingerprintmeta.h"
#include "videoview.h"

GST_DEBUG_CATEGORY_STATIC(gst_weight_overlay_debug);
#define GST_CAT_DEFAULT gst_weight_overlay_debug

namespace
{

constexpr GstWeightOverlayRegion kDefaultRegion = GST_WEIGHT_OVERLAY_REGION_BOX;
constexpr gboolean kDefaultDrawBoxes = TRUE;
constexpr gboolean kDefaultDrawGrid = FALSE;
constexpr double kDefaultAlpha = 1.0;
constexpr GstWeightOverlayScale kDefaultScale = GST_WEIGHT_OVERLAY_SCALE_LINEAR;
constexpr int kDefaultTiles = cht::kPaperTiles;

struct Settings {
    GstWeightOverlayRegion region = kDefaultRegion;
    bool drawBoxes = kDefaultDrawBoxes;
    bool drawGrid = kDefaultDrawGrid;
    double alpha = kDefaultAlpha;
    GstWeightOverlayScale scale = kDefaultScale;
    int tilesX = kDefaultTiles;
    int tilesY = kDefaultTiles;
    guint gridTarget = 0;
};

struct Rgb {
    std::uint8_t r, g, b;
};

// Twelve well separated colours; target id n always gets entry (n - 1) % 12.
constexpr Rgb kIdColors[] = {
    {255, 64, 64},
    {64, 200, 255},
    {255, 210, 0},
    {120, 255, 80},
    {255, 100, 255},
    {255, 150, 40},
    {0, 255, 200},
    {180, 120, 255},
    {255, 255, 255},
    {200, 255, 0},
    {255, 0, 128},
    {0, 140, 255},
};

Rgb idColor(guint id)
{
    return kIdColors[(id == 0 ? 0 : id - 1) % G_N_ELEMENTS(kIdColors)];
}

} // namespace

struct GstWeightOverlayPrivate {
    chtgst::Mutex settingsMutex;
    Settings settings CHT_GUARDED_BY(settingsMutex);
};

struct _GstWeightOverlay {
    GstVideoFilter parent;
    GstWeightOverlayPrivate *priv;
};

G_DEFINE_TYPE(GstWeightOverlay, gst_weight_overlay, GST_TYPE_VIDEO_FILTER)
GST_ELEMENT_REGISTER_DEFINE(weightoverlay, "weightoverlay", GST_RANK_NONE, GST_TYPE_WEIGHT_OVERLAY)

CHT_DEFINE_ENUM_TYPE(gst_weight_overlay_region_get_type, "GstWeightOverlayRegion",
    {GST_WEIGHT_OVERLAY_REGION_NONE, "No weight view", "none"},
    {GST_WEIGHT_OVERLAY_REGION_BOX, "Inside each target's box (Fig. 2)", "box"},
    {GST_WEIGHT_OVERLAY_REGION_SEARCH, "Over each target's search area", "search-area"},
    {GST_WEIGHT_OVERLAY_REGION_FRAME, "Over the whole frame, with the weights of the grid target",
        "frame"})

CHT_DEFINE_ENUM_TYPE(gst_weight_overlay_scale_get_type, "GstWeightOverlayScale",
    {GST_WEIGHT_OVERLAY_SCALE_LINEAR, "grey = 255 w / w_max", "linear"},
    {GST_WEIGHT_OVERLAY_SCALE_LOG, "grey = 255 log(1 + w) / log(1 + w_max)", "log"})

namespace
{

std::uint8_t lumaOf(const Rgb &c)
{
    return static_cast<std::uint8_t>(
        std::lround(16.0 + (65.481 * c.r + 128.553 * c.g + 24.966 * c.b) / 255.0));
}
std::uint8_t uOf(const Rgb &c)
{
    return static_cast<std::uint8_t>(
        std::lround(128.0 + (-37.797 * c.r - 74.203 * c.g + 112.0 * c.b) / 255.0));
}
std::uint8_t vOf(const Rgb &c)
{
    return static_cast<std::uint8_t>(
        std::lround(128.0 + (112.0 * c.r - 93.786 * c.g - 18.214 * c.b) / 255.0));
}

// Draws on a mapped frame of any supported format through OpenCV matrices wrapping its planes.
class Canvas
{
public:
    explicit Canvas(GstVideoFrame *frame)
        : frame_(frame)
    {
        format_
            = chtgst::toPixelFormat(GST_VIDEO_FRAME_FORMAT(frame)).value_or(cht::PixelFormat::RGB);
        width_ = GST_VIDEO_FRAME_WIDTH(frame);
        height_ = GST_VIDEO_FRAME_HEIGHT(frame);
        auto plane = [&](int p, int rows, int cols, int type) {
            return cv::Mat(rows, cols, type, GST_VIDEO_FRAME_PLANE_DATA(frame, p),
                GST_VIDEO_FRAME_PLANE_STRIDE(frame, p));
        };
        if (auto layout = cht::packedLayout(format_)) {
            layout_ = *layout;
            planes_.push_back(
                plane(0, height_, width_, layout->bytesPerPixel == 3 ? CV_8UC3 : CV_8UC4));
        } else if (format_ == cht::PixelFormat::GRAY8) {
            planes_.push_back(plane(0, height_, width_, CV_8UC1));
        } else if (format_ == cht::PixelFormat::I420) {
            planes_.push_back(plane(0, height_, width_, CV_8UC1));
            planes_.push_back(plane(1, (height_ + 1) / 2, (width_ + 1) / 2, CV_8UC1));
            planes_.push_back(plane(2, (height_ + 1) / 2, (width_ + 1) / 2, CV_8UC1));
        } else {
            planes_.push_back(plane(0, height_, width_, CV_8UC1));
            planes_.push_back(plane(1, (height_ + 1) / 2, (width_ + 1) / 2, CV_8UC2));
        }
    }

    int width() const { return width_; }
    int height() const { return height_; }

    void rect(const cht::Box &b, const Rgb &c, int thickness)
    {
        // The corners in 64 bits, clamped to the frame grown by more than the line's width: a
        // box from ROI meta may reach 2^31, and what lies outside is not drawn anyway.
        const long long margin = thickness < 0 ? 1 : thickness + 1;
        auto clampX
            = [&](long long v) { return std::clamp<long long>(v, -margin, width_ + margin); };
        auto clampY
            = [&](long long v) { return std::clamp<long long>(v, -margin, height_ + margin); };
        const long long x0 = clampX(b.x), y0 = clampY(b.y);
        const long long x1 = clampX(static_cast<long long>(b.x) + b.width - 1);
        const long long y1 = clampY(static_cast<long long>(b.y) + b.height - 1);
        forEachPlane(c, [&](cv::Mat &m, const cv::Scalar &s, double scale) {
            const cv::Point p0(static_cast<int>(x0 * scale), static_cast<int>(y0 * scale));
            const cv::Point p1(static_cast<int>(x1 * scale), static_cast<int>(y1 * scale));
            cv::rectangle(m, p0, p1, s,
                thickness < 0 ? cv::FILLED : std::max(1, static_cast<int>(thickness * scale)));
        });
    }

    void text(const std::string &label, int x, int y, const Rgb &c)
    {
        // A dark plate behind the label keeps it legible on any background.
        int baseline = 0;
        const double fontScale = 0.4;
        const cv::Size size
            = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, fontScale, 1, &baseline);
        const int top = std::clamp(y - size.height - 4, 0, std::max(0, height_ - size.height - 4));
        const int left = std::clamp(x, 0, std::max(0, width_ - size.width - 4));
        rect(cht::Box{left, top, size.width + 4, size.height + 4}, Rgb{0, 0, 0}, -1);
        forEachPlane(c, [&](cv::Mat &m, const cv::Scalar &s, double scale) {
            if (scale < 1.0)
                return; // chroma planes: the plate's colour is enough
            cv::putText(m, label, cv::Point(left + 2, top + size.height + 1),
                cv::FONT_HERSHEY_SIMPLEX, fontScale, s, 1, cv::LINE_AA);
        });
    }

    // Sets pixel (x, y) to grey `value` blended with alpha; chroma goes to neutral.
    void grey(int x, int y, std::uint8_t value, double alpha)
    {
        auto blend = [alpha](std::uint8_t old, double v) {
            return static_cast<std::uint8_t>(std::lround(old + alpha * (v - old)));
        };
        if (format_ == cht::PixelFormat::GRAY8) {
            std::uint8_t &p = planes_[0].at<std::uint8_t>(y, x);
            p = blend(p, value);
            return;
        }
        if (!planes_.empty() && planes_[0].channels() >= 3) {
            std::uint8_t *p = planes_[0].ptr<std::uint8_t>(y) + x * layout_.bytesPerPixel;
            p[layout_.red] = blend(p[layout_.red], value);
            p[layout_.green] = blend(p[layout_.green], value);
            p[layout_.blue] = blend(p[layout_.blue], value);
            return;
        }
        std::uint8_t &luma = planes_[0].at<std::uint8_t>(y, x);
        luma = blend(luma, 16.0 + value * 219.0 / 255.0);
        if ((x & 1) == 0 && (y & 1) == 0) {
            if (format_ == cht::PixelFormat::I420) {
                std::uint8_t &u = planes_[1].at<std::uint8_t>(y / 2, x / 2);
                std::uint8_t &v = planes_[2].at<std::uint8_t>(y / 2, x / 2);
                u = blend(u, 128);
                v = blend(v, 128);
            } else {
                cv::Vec2b &uv = planes_[1].at<cv::Vec2b>(y / 2, x / 2);
                uv[0] = blend(uv[0], 128);
                uv[1] = blend(uv[1], 128);
            }
        }
    }

private:
    template <typename Fn> void forEachPlane(const Rgb &c, Fn fn)
    {
        if (planes_.empty())
            return;
        if (planes_[0].channels() >= 3) {
            double v[4] = {255, 255, 255, 255};
            v[layout_.red] = c.r;
            v[layout_.green] = c.g;
            v[layout_.blue] = c.b;
            fn(planes_[0], cv::Scalar(v[0], v[1], v[2], v[3]), 1.0);
        } else if (format_ == cht::PixelFormat::GRAY8) {
            fn(planes_[0], cv::Scalar(cht::bt601Luma<double>(c.r, c.g, c.b)), 1.0);
        } else if (format_ == cht::PixelFormat::I420) {
            fn(planes_[0], cv::Scalar(lumaOf(c)), 1.0);
            fn(planes_[1], cv::Scalar(uOf(c)), 0.5);
            fn(planes_[2], cv::Scalar(vOf(c)), 0.5);
        } else {
            fn(planes_[0], cv::Scalar(lumaOf(c)), 1.0);
            fn(planes_[1], cv::Scalar(uOf(c), vOf(c)), 0.5);
        }
    }

    GstVideoFrame *frame_;
    cht::PixelFormat format_;
    cht::PackedLayout layout_{3, 0, 1, 2};
    int width_ = 0, height_ = 0;
    std::vector<cv::Mat> planes_;
};

// Grey value of weight w: linear against w_max, or logarithmic (see the weight-scale property).
std::uint8_t greyOf(double w, double wMax, GstWeightOverlayScale scale)
{
    if (wMax <= 0.0 || w <= 0.0)
        return 0;
    const double v
        = scale == GST_WEIGHT_OVERLAY_SCALE_LOG ? std::log1p(w) / std::log1p(wMax) : w / wMax;
    return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

void drawWeights(Canvas &canvas, const GstVideoFrame *frame, const GstChtFingerprintMeta *fp,
    const cht::Box &region, const Settings &s)
{
    const cht::ImageView view = chtgst::viewOf(*frame);
    const int k = static_cast<int>(fp->color_bits);
    if (static_cast<int>(fp->channels) != cht::channelCount(view.format)
        || !cht::ColorQuantizer::validate(view.format, k, chtgst::toCoreSpace(fp->color_space)))
        return; // a fingerprint learned on another format cannot be applied to this one
    cht::ColorQuantizer q(view.format, k, chtgst::toCoreSpace(fp->color_space));
    cht::IndexMap map;
    q.quantize(view, region, &map);
    const cht::Box r = map.region();
    gsize size = 0;
    const auto *w = static_cast<const double *>(g_bytes_get_data(fp->weights, &size));
    const std::size_t bins = size / sizeof(double);
    // One grey value per colour, computed once.
    std::vector<std::uint8_t> lut(bins);
    for (std::size_t i = 0; i < bins; ++i)
        lut[i] = greyOf(w[i], fp->w_max, s.scale);
    for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
            const std::uint16_t i = map.at(x, y);
            canvas.grey(x, y, i < bins ? lut[i] : 0, s.alpha);
        }
}

} // namespace

static GstFlowReturn gst_weight_overlay_transform_frame_ip(
    GstVideoFilter *filter, GstVideoFrame *frame)
{
    auto *self = GST_WEIGHT_OVERLAY(filter);
    Settings s;
    {
        chtgst::MutexLocker lock(self->priv->settingsMutex);
        s = self->priv->settings;
    }
    GstBuffer *buf = frame->buffer;
    Canvas canvas(frame);
    const cht::Box bounds{0, 0, canvas.width(), canvas.height()};

    struct Entry {
        guint id;
        cht::Box box;
        double confidence;
    };
    std::vector<Entry> boxes;
    for (const chtgst::RoiEntry &roi : chtgst::roisOf(buf))
        boxes.push_back(Entry{static_cast<guint>(std::max(0, roi.id)), roi.box, roi.confidence});
    std::vector<const GstChtFingerprintMeta *> prints;
    gpointer state = nullptr;
    GstMeta *meta;
    while (
        (meta = gst_buffer_iterate_meta_filtered(buf, &state, GST_CHT_FINGERPRINT_META_API_TYPE)))
        prints.push_back(reinterpret_cast<GstChtFingerprintMeta *>(meta));
    std::sort(
        prints.begin(), prints.end(), [](auto *a, auto *b) { return a->target_id < b->target_id; });
    std::sort(boxes.begin(), boxes.end(), [](auto &a, auto &b) { return a.id < b.id; });

    // The grid's target: the chosen id, else the lowest id present.
    const Entry *gridEntry = nullptr;
    for (const Entry &e : boxes)
        if (s.gridTarget == 0 || e.id == s.gridTarget) {
            gridEntry = &e;
            break;
        }
    // weight-region=frame shows the grid target's weights: grid-target's own, or none while that
    // target is absent (never another target's); grid-target=0: the lowest id present.
    const GstChtFingerprintMeta *gridPrint = nullptr;
    for (auto *fp : prints)
        if (s.gridTarget != 0 ? fp->target_id == s.gridTarget
                              : !gridEntry || fp->target_id == gridEntry->id) {
            gridPrint = fp;
            break;
        }

    switch (s.region) {
    case GST_WEIGHT_OVERLAY_REGION_BOX:
        for (auto *fp : prints)
            drawWeights(canvas, frame, fp, cht::Box{fp->x, fp->y, fp->width, fp->height}, s);
        break;
    case GST_WEIGHT_OVERLAY_REGION_SEARCH:
        for (auto *fp : prints)
            drawWeights(canvas, frame, fp,
                cht::intersect(
                    cht::expand(cht::Box{fp->x, fp->y, fp->width, fp->height}, fp->search_radius),
                    bounds),
                s);
        break;
    case GST_WEIGHT_OVERLAY_REGION_FRAME:
        if (gridPrint)
            drawWeights(canvas, frame, gridPrint, bounds, s);
        break;
    default:
        break;
    }

    if (s.drawGrid) {
        const Rgb gridColor{160, 160, 160};
        for (int i = 1; i < s.tilesX; ++i) {
            const int x = i * canvas.width() / s.tilesX;
            canvas.rect(cht::Box{x, 0, 1, canvas.height()}, gridColor, -1);
        }
        for (int i = 1; i < s.tilesY; ++i) {
            const int y = i * canvas.height() / s.tilesY;
            canvas.rect(cht::Box{0, y, canvas.width(), 1}, gridColor, -1);
        }
        if (gridEntry) {
            const cht::TileGrid grid{s.tilesX, s.tilesY};
            const cht::Tile t = cht::tileOf(gridEntry->box.centerX(), gridEntry->box.centerY(),
                canvas.width(), canvas.height(), grid);
            const int x0 = t.column * canvas.width() / s.tilesX;
            const int x1 = (t.column + 1) * canvas.width() / s.tilesX;
            const int y0 = t.row * canvas.height() / s.tilesY;
            const int y1 = (t.row + 1) * canvas.height() / s.tilesY;
            canvas.rect(cht::Box{x0, y0, x1 - x0 + 1, y1 - y0 + 1}, idColor(gridEntry->id), 2);
        }
    }

    if (s.drawBoxes) {
        for (const Entry &e : boxes) {
            if (cht::intersect(e.box, bounds).empty())
                continue; // off the frame: neither the box nor a label pushed into view
            const Rgb c = idColor(e.id);
            canvas.rect(e.box, c, 2);
            char label[48];
            if (e.confidence >= 0.0)
                g_snprintf(label, sizeof label, "%u %.2f", e.id, e.confidence);
            else
                g_snprintf(label, sizeof label, "%u", e.id);
            canvas.text(label, e.box.x, e.box.y, c);
        }
    }
    return GST_FLOW_OK;
}

namespace
{

using chtgst::PropertyTable;
namespace rows = chtgst::rows;

const PropertyTable<Settings> &propertyTable()
{
    static const PropertyTable<Settings> table(
        {
            rows::enumRow<Settings>("weight-region", "Weight region",
                "Where pixels are replaced by their colour's weight as grey", CHT_FIELD(region),
                gst_weight_overlay_region_get_type),
            rows::boolRow<Settings>("draw-boxes", "Draw boxes",
                "Draw each ROI with its id and confidence, in a colour per id",
                CHT_FIELD(drawBoxes)),
            rows::boolRow<Settings>("draw-grid", "Draw grid",
                "Draw the servo tile grid and the grid target's tile (Fig. 7)",
                CHT_FIELD(drawGrid)),
            rows::doubleRow<Settings>("alpha", "Alpha",
                "Opacity of the weight view: 1 replaces the picture, 0 leaves it", CHT_FIELD(alpha),
                0.0, 1.0),
            rows::enumRow<Settings>("weight-scale", "Weight scale",
                "How a weight becomes a grey value", CHT_FIELD(scale),
                gst_weight_overlay_scale_get_type),
            rows::intRow<Settings>("tiles-x", "Tiles across",
                "Grid columns (as tileservo's tiles-x)", CHT_FIELD(tilesX), 1, 255),
            rows::intRow<Settings>("tiles-y", "Tiles down", "Grid rows (as tileservo's tiles-y)",
                CHT_FIELD(tilesY), 1, 255),
            rows::uintRow<Settings>("grid-target", "Grid target",
                "Target id whose tile the grid highlights; 0 = the lowest id present",
                CHT_FIELD(gridTarget), 0, G_MAXUINT),
        },
        1);
    return table;
}

} // namespace

static GstWeightOverlayPrivate *privOf(GObject *object)
{
    return GST_WEIGHT_OVERLAY(object)->priv;
}

static void gst_weight_overlay_init(GstWeightOverlay *self)
{
    self->priv = new GstWeightOverlayPrivate();
}

static void gst_weight_overlay_finalize(GObject *object)
{
    auto *self = GST_WEIGHT_OVERLAY(object);
    delete self->priv;
    self->priv = nullptr;
    G_OBJECT_CLASS(gst_weight_overlay_parent_class)->finalize(object);
}

static void gst_weight_overlay_class_init(GstWeightOverlayClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS(klass);

    GST_DEBUG_CATEGORY_INIT(
        gst_weight_overlay_debug, "weightoverlay", 0, "colour fingerprint overlay");
    gobject_class->finalize = gst_weight_overlay_finalize;

    chtgst::installProperties<propertyTable, privOf>(gobject_class,
        static_cast<GParamFlags>(
            G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING));

    gst_element_class_set_static_metadata(element_class, "Colour fingerprint overlay",
        "Filter/Effect/Video",
        "Draws the tracker's colour weights, boxes, ids and the servo tile grid",
        "colorhisttrack developers");
    chtgst::addVideoPadTemplates(element_class);
    filter_class->transform_frame_ip = GST_DEBUG_FUNCPTR(gst_weight_overlay_transform_frame_ip);

    gst_type_mark_as_plugin_api(
        gst_weight_overlay_region_get_type(), static_cast<GstPluginAPIFlags>(0));
    gst_type_mark_as_plugin_api(
        gst_weight_overlay_scale_get_type(), static_cast<GstPluginAPIFlags>(0));
}
