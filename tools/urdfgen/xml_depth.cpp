// urdfgen: the nesting depth of the raw XML, measured without recursion before tinyxml sees the
// text. tinyxml's parser (and urdfdom's, which uses it) recurses once per level and overflows the
// stack some 50,000 levels deep; urdfgen's own walks over the elements recurse as well.
#include "urdfgen.h"

#include <algorithm>
#include <cstring>

namespace urdfgen {

namespace {

bool starts_with(const std::string &s, size_t at, const char *prefix)
{
    return s.compare(at, std::strlen(prefix), prefix) == 0;
}

// Index of the first character after `end` at or after `from` (s.size() when there is none);
// counts the newlines passed in line.
size_t skip_past(const std::string &s, size_t from, const char *end, size_t &line)
{
    size_t at = s.find(end, from);
    size_t stop = at == std::string::npos ? s.size() : at + std::strlen(end);
    for (size_t i = from; i < stop; i++) line += s[i] == '\n';
    return stop;
}

// tinyxml's test for an element's first name character (bytes above 126 count as letters).
bool starts_element(unsigned char c) { return c > 126 || c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// The element name of the start tag at s[at] ('<'), cut short for a message.
std::string tag_name(const std::string &s, size_t at)
{
    size_t end = s.find_first_of(" \t\r\n/>", at + 1);
    return s.substr(at + 1, std::min(end, s.size()) - at - 1).substr(0, 40);
}

}  // namespace

void check_depth(const std::string &xml)
{
    size_t depth = 0, line = 1, i = 0;
    while (i < xml.size()) {
        char c = xml[i];
        if (c != '<') {
            line += c == '\n';
            i++;
        } else if (starts_with(xml, i, "<!--")) {
            i = skip_past(xml, i, "-->", line);
        } else if (starts_with(xml, i, "<![CDATA[")) {
            i = skip_past(xml, i, "]]>", line);
        } else if (i + 1 < xml.size() && starts_element(static_cast<unsigned char>(xml[i + 1]))) {
            // A start tag: '>' ends it, except inside a quoted attribute value; "/>" closes it too.
            size_t start = i, start_line = line;
            char quote = 0, last = 0;
            for (i++; i < xml.size() && (quote || xml[i] != '>'); i++) {
                line += xml[i] == '\n';
                if (quote && xml[i] == quote) quote = 0;
                else if (!quote && (xml[i] == '"' || xml[i] == '\'')) quote = xml[i];
                last = xml[i];
            }
            i++;
            if (last == '/') continue;
            if (++depth > kMaxXmlDepth)
                throw InputError("XML line " + std::to_string(start_line),
                                 "element <" + tag_name(xml, start) + "> is nested " + std::to_string(depth) +
                                     " deep, more than the " + std::to_string(kMaxXmlDepth) + " urdfgen reads",
                                 "remove the extra nesting; robot > link > visual > geometry > box is 5 levels");
        } else {
            // An end tag, or what tinyxml reads up to the next '>' (<?xml ...?>, <!DOCTYPE ...>, stray '<').
            if (i + 1 < xml.size() && xml[i + 1] == '/' && depth > 0) depth--;
            i = skip_past(xml, i, ">", line);
        }
    }
}

}  // namespace urdfgen
