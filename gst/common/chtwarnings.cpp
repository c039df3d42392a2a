// SPDX-License-Identifier: LGPL-2.1-or-later
#include "chtwarnings.h"

#include <utility>

namespace chtgst
{

namespace
{

bool hasBus(GstElement *element)
{
    GstBus *bus = gst_element_get_bus(element);
    if (!bus)
        return false;
    gst_object_unref(bus);
    return true;
}

// The element's factory name (as the user wrote it on the launch line), else its type's.
const char *elementName(GstElement *element)
{
    GstElementFactory *factory = gst_element_get_factory(element);
    return factory ? gst_plugin_feature_get_name(GST_PLUGIN_FEATURE(factory))
                   : G_OBJECT_TYPE_NAME(element);
}

void post(GstElement *element, const std::string &text, const std::string &detail)
{
    GST_WARNING_OBJECT(element, "%s", text.c_str());
    if (detail.empty())
        GST_ELEMENT_WARNING(element, RESOURCE, SETTINGS, ("%s", text.c_str()), (nullptr));
    else
        GST_ELEMENT_WARNING(
            element, RESOURCE, SETTINGS, ("%s", text.c_str()), ("%s", detail.c_str()));
}

} // namespace

void SettingWarnings::warn(GstElement *element, const std::string &text, const std::string &detail)
{
    if (hasBus(element)) {
        post(element, text, detail);
        return;
    }
    if (detail.empty())
        g_warning("%s: %s", elementName(element), text.c_str());
    else
        g_warning("%s: %s (%s)", elementName(element), text.c_str(), detail.c_str());
    chtgst::MutexLocker lock(mutex_);
    pending_.push_back({text, detail});
}

void SettingWarnings::postPending(GstElement *element)
{
    if (!hasBus(element))
        return;
    std::vector<Pending> pending;
    {
        chtgst::MutexLocker lock(mutex_);
        pending.swap(pending_);
    }
    for (const Pending &p : pending)
        post(element, p.text, p.detail);
}

} // namespace chtgst
