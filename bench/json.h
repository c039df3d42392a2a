// SPDX-License-Identifier: LGPL-2.1-or-later
// A small JSON value for chtbench's results file: objects keep their insertion order, numbers
// that are not finite are written as null. Strings and numbers are written by the project's one
// JSON writer (gst/common/chtjson.h), which chtmetapublish uses too.
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "chtjson.h"

namespace chtbench
{

class Json
{
public:
    enum class Type { Null, Bool, Number, String, Array, Object };

    Json() = default;
    Json(double v)
        : type_(Type::Number)
        , number_(v)
    {
    }
    Json(int v)
        : Json(static_cast<double>(v))
    {
    }
    Json(std::size_t v)
        : Json(static_cast<double>(v))
    {
    }
    Json(bool v)
        : type_(Type::Bool)
        , number_(v ? 1 : 0)
    {
    }
    Json(std::string v)
        : type_(Type::String)
        , string_(std::move(v))
    {
    }
    Json(const char *v)
        : Json(std::string(v))
    {
    }
    Json(const std::vector<double> &v)
        : type_(Type::Array)
    {
        for (double d : v)
            items_.emplace_back(std::string(), Json(d));
    }

    static Json object()
    {
        Json j;
        j.type_ = Type::Object;
        return j;
    }
    static Json array()
    {
        Json j;
        j.type_ = Type::Array;
        return j;
    }

    // Object member (replaced when present) or array element.
    Json &operator[](const std::string &key)
    {
        if (type_ == Type::Null)
            type_ = Type::Object;
        for (auto &kv : items_)
            if (kv.first == key)
                return kv.second;
        items_.emplace_back(key, Json());
        return items_.back().second;
    }
    const Json *find(const std::string &key) const
    {
        for (const auto &kv : items_)
            if (kv.first == key)
                return &kv.second;
        return nullptr;
    }
    Json &push(Json v)
    {
        if (type_ == Type::Null)
            type_ = Type::Array;
        items_.emplace_back(std::string(), std::move(v));
        return items_.back().second;
    }
    Type type() const { return type_; }
    double number() const { return number_; }
    std::size_t size() const { return items_.size(); }

    void write(std::ostream &out, int indent = 0) const
    {
        switch (type_) {
        case Type::Null:
            out << "null";
            break;
        case Type::Bool:
            out << (number_ != 0 ? "true" : "false");
            break;
        case Type::Number: {
            std::string text;
            chtjson::appendNumber(text, number_, chtjson::Digits::Significant6);
            out << text;
        } break;
        case Type::String:
            writeString(out, string_);
            break;
        case Type::Array:
        case Type::Object: {
            const bool obj = type_ == Type::Object;
            // Arrays of plain numbers stay on one line (curves), the rest is indented.
            bool flat = !obj;
            for (const auto &kv : items_)
                flat = flat && kv.second.type_ != Type::Array && kv.second.type_ != Type::Object;
            out << (obj ? '{' : '[');
            bool first = true;
            for (const auto &kv : items_) {
                out << (first ? "" : ",");
                first = false;
                if (!flat)
                    out << '\n' << std::string(static_cast<std::size_t>(indent + 1), ' ');
                if (obj) {
                    writeString(out, kv.first);
                    out << ':';
                }
                kv.second.write(out, indent + 1);
            }
            if (!flat && !items_.empty())
                out << '\n' << std::string(static_cast<std::size_t>(indent), ' ');
            out << (obj ? '}' : ']');
            break;
        }
        }
    }

private:
    static void writeString(std::ostream &out, const std::string &s)
    {
        std::string text;
        chtjson::appendString(text, s);
        out << text;
    }

    Type type_ = Type::Null;
    double number_ = 0;
    std::string string_;
    std::vector<std::pair<std::string, Json>> items_;
};

} // namespace chtbench
