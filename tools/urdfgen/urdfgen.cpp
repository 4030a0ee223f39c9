// urdfgen: turns a URDF robot description into the constant C tables of the firmware (ks_model).
//   urdfgen [--ee LINK[,LINK...]] [--expect-name NAME] IN.urdf OUT.c
//   urdfgen --registry OUT.c NAME...
// Bad input: one line "urdfgen: FILE: ELEMENT: what is wrong (how to fix)" on stderr, exit 1; an OUT.c that
// cannot be written: "urdfgen: OUT.c: what failed: why (how to fix)", exit 1. Usage errors: exit 2.
#include "urdfgen.h"

#include <iostream>
#include <sstream>

namespace {

const char kUsage[] =
    "usage: urdfgen [--ee LINK[,LINK...]] [--expect-name NAME] IN.urdf OUT.c\n"
    "       urdfgen --registry OUT.c NAME...\n";

int usage(const std::string &why)
{
    std::cerr << "urdfgen: " << why << "\n" << kUsage;
    return 2;
}

std::vector<std::string> split_commas(const std::string &s)
{
    std::vector<std::string> out;
    std::string item;
    std::istringstream in(s);
    while (std::getline(in, item, ',')) out.push_back(item);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
}

int run_registry(const std::vector<std::string> &args)
{
    if (args.size() < 2) return usage("--registry needs OUT.c and at least one robot name");
    const std::string &out = args[0];
    try {
        urdfgen::write_file(out, urdfgen::registry_to_c(std::vector<std::string>(args.begin() + 1, args.end())));
    } catch (const std::runtime_error &e) {  // InputError or WriteError: both are about OUT.c
        std::cerr << "urdfgen: " << out << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "--registry") return run_registry({args.begin() + 1, args.end()});

    std::vector<std::string> ees, files;
    std::string expect_name;
    for (size_t i = 0; i < args.size(); i++) {
        if (args[i] == "--ee" || args[i] == "--expect-name") {
            if (i + 1 == args.size()) return usage(args[i] + " needs a value");
            if (args[i] == "--expect-name") {
                expect_name = args[++i];
                continue;
            }
            for (const std::string &l : split_commas(args[++i])) {
                if (l.empty()) return usage("--ee: empty link name in '" + args[i] + "'");
                ees.push_back(l);
            }
        } else if (args[i].size() > 1 && args[i][0] == '-') {
            return usage("unknown option '" + args[i] + "'");
        } else {
            files.push_back(args[i]);
        }
    }
    if (files.size() != 2) return usage("expected IN.urdf and OUT.c");
    const std::string &in = files[0], &out = files[1];
    try {
        std::string xml = urdfgen::read_file(in);
        urdfgen::RawRobot raw = urdfgen::read_raw(xml);
        if (!expect_name.empty() && raw.name != expect_name)
            throw urdfgen::InputError("robot '" + raw.name + "'", "the build expects the name '" + expect_name + "'",
                                      "make <robot name> equal to the file's base name");
        urdfgen::GenModel m = urdfgen::build_model(xml, raw, ees);
        urdfgen::write_file(out, urdfgen::model_to_c(m, in));
        std::cout << m.name << ": " << m.joints.size() << " joints, " << m.ees.size() << " EEs, "
                  << (m.task_dim == 3 ? "planar" : "spatial") << " (task_dim " << m.task_dim << ")\n";
    } catch (const urdfgen::InputError &e) {
        std::cerr << "urdfgen: " << in << ": " << e.what() << "\n";
        return 1;
    } catch (const urdfgen::WriteError &e) {
        std::cerr << "urdfgen: " << out << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
