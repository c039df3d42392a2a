// SPDX-License-Identifier: LGPL-2.1-or-later
// A test-only plugin: `chtroitotrack` turns colorhisttrack's ROI meta into GstChtTrackMeta on
// buffers that have none, so the tests of the tracking meta's readers (Python, chtmetapublish)
// run before colorhisttrack attaches the tracking meta itself. It does nothing on a buffer
// that already carries tracking meta, so the same tests check the real element's meta then.
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/gstvideometa.h>

#include <map>

#include "gstchttrackmeta.h"

#define GST_TYPE_CHT_ROI_TO_TRACK (gst_cht_roi_to_track_get_type())
G_DECLARE_FINAL_TYPE(
    GstChtRoiToTrack, gst_cht_roi_to_track, GST, CHT_ROI_TO_TRACK, GstBaseTransform)

struct _GstChtRoiToTrack {
    GstBaseTransform parent;
    std::map<guint, GstClockTime> *firstSeen; // id -> running time of its first ROI meta
};

G_DEFINE_TYPE(GstChtRoiToTrack, gst_cht_roi_to_track, GST_TYPE_BASE_TRANSFORM)

static GstFlowReturn gst_cht_roi_to_track_transform_ip(GstBaseTransform *trans, GstBuffer *buf)
{
    auto *self = GST_CHT_ROI_TO_TRACK(trans);
    if (gst_buffer_get_n_cht_track_metas(buf) > 0)
        return GST_FLOW_OK; // the tracker attached its own
    const GstClockTime running
        = gst_segment_to_running_time(&trans->segment, GST_FORMAT_TIME, GST_BUFFER_PTS(buf));
    gpointer iter = nullptr;
    GstMeta *meta;
    while ((meta = gst_buffer_iterate_meta_filtered(
                buf, &iter, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
        auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
        const GstStructure *p = gst_video_region_of_interest_meta_get_param(roi, "colorhisttrack");
        if (!p || roi->id < 0)
            continue;
        gdouble confidence = 0.0;
        gst_structure_get_double(p, "confidence", &confidence);
        const guint id = static_cast<guint>(roi->id);
        auto seen = self->firstSeen->emplace(id, running).first;
        gst_buffer_add_cht_track_meta(buf, id, g_quark_to_string(roi->roi_type),
            static_cast<gint>(roi->x), static_cast<gint>(roi->y), static_cast<gint>(roi->w),
            static_cast<gint>(roi->h), confidence, GST_CHT_TRACK_STATE_TRACKING, seen->second);
    }
    return GST_FLOW_OK;
}

static gboolean gst_cht_roi_to_track_start(GstBaseTransform *trans)
{
    GST_CHT_ROI_TO_TRACK(trans)->firstSeen->clear();
    return TRUE;
}

static void gst_cht_roi_to_track_init(GstChtRoiToTrack *self)
{
    self->firstSeen = new std::map<guint, GstClockTime>();
    gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_cht_roi_to_track_finalize(GObject *object)
{
    delete GST_CHT_ROI_TO_TRACK(object)->firstSeen;
    G_OBJECT_CLASS(gst_cht_roi_to_track_parent_class)->finalize(object);
}

static void gst_cht_roi_to_track_class_init(GstChtRoiToTrackClass *klass)
{
    G_OBJECT_CLASS(klass)->finalize = gst_cht_roi_to_track_finalize;
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    gst_element_class_set_static_metadata(element_class, "ROI meta to tracking meta (tests)",
        "Filter/Metadata", "Test helper: tracking meta from colorhisttrack's ROI meta",
        "colorhisttrack developers");
    GstCaps *caps = gst_caps_from_string("video/x-raw; video/x-raw(ANY)");
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
    gst_caps_unref(caps);
    GST_BASE_TRANSFORM_CLASS(klass)->transform_ip = gst_cht_roi_to_track_transform_ip;
    GST_BASE_TRANSFORM_CLASS(klass)->start = gst_cht_roi_to_track_start;
}

static gboolean plugin_init(GstPlugin *plugin)
{
    return gst_element_register(plugin, "chtroitotrack", GST_RANK_NONE, GST_TYPE_CHT_ROI_TO_TRACK);
}

GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, chttesthelper,
    "Test helpers of colorhisttrack (never installed)", plugin_init, "0.1.0", "LGPL",
    "colorhisttrack-tests", PACKAGE_ORIGIN)
