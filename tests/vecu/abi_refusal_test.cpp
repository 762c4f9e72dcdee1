// The loader refuses every plug-in that does not fit the ABI, with a message that names the
// file and the defect, and never calls into a refused plug-in.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include "vecu_test_support.hpp"
#include "vecusim/vecu/plugin_library.hpp"

namespace vecusim::vecu {
namespace {

using testing::test_plugin;

std::string load_error(const std::string& file) {
  try {
    PluginLibrary::load(file);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::plugin_load) << e.what();
    return e.what();
  }
  return "no error";
}

std::string create_error(const std::string& file) {
  try {
    VecuComponent v("v", PluginLibrary::load(file));
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::plugin_load) << e.what();
    return e.what();
  }
  return "no error";
}

TEST(AbiRefusal, NoSuchFile) {
  const std::string f = test_plugin("does_not_exist");
  EXPECT_EQ(load_error(f), "plug-in '" + f + "': no such file");
}

TEST(AbiRefusal, NotASharedLibrary) {
  const std::string f = ::testing::TempDir() + "/not_a_library.so";
  std::ofstream(f) << "This is a text file that someone named like a plug-in, long enough for an ELF header.\n";
  EXPECT_EQ(load_error(f), "plug-in '" + f + "': is not an ELF file");
}

TEST(AbiRefusal, ATruncatedPlugInIsRefusedBeforeItIsMapped) {
  // Cut anywhere, a plug-in must give a message: the dynamic loader would map the missing
  // pages and die of SIGBUS on the first access.
  const std::string whole = std::string(VECUSIM_BINARY_DIR) + "/lib/hello_vecu.so";
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 20'000u);
  const std::string f = ::testing::TempDir() + "/truncated_plugin.so";
  std::vector<std::size_t> cuts = {0, 1, 40, 63, 64, 100, 1000, bytes.size() - 1};
  for (std::size_t at = 4096; at < bytes.size(); at += 4093) cuts.push_back(at);
  for (const std::size_t cut : cuts) {
    std::ofstream(f, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
    const std::string error = load_error(f);
    const bool located =
        error.starts_with("plug-in '" + f + "': is cut short (" + std::to_string(cut) + " bytes): its ") ||
        error.starts_with("plug-in '" + f + "': is " + std::to_string(cut) + " bytes long, too short");
    EXPECT_TRUE(located) << "cut at " << cut << ": " << error;
  }
  std::remove(f.c_str());
}

TEST(AbiRefusal, ADependencyThatDoesNotLoadGivesTheLoadersReason) {
  const std::string f = test_plugin("broken_missing_dependency");
  EXPECT_EQ(load_error(f), "plug-in '" + f +
                               "': does not load: libvecu_test_missing_dep.so: cannot open shared object file: No such "
                               "file or directory");
}

TEST(AbiRefusal, NoEntrySymbol) {
  const std::string f = test_plugin("broken_no_entry");
  EXPECT_EQ(
      load_error(f),
      "plug-in '" + f + "': has no entry symbol 'Vecu_GetPluginApi' (a vECU plug-in defines it with VECU_PLUGIN)");
}

TEST(AbiRefusal, NoDescriptor) {
  const std::string f = test_plugin("broken_null_descriptor");
  EXPECT_EQ(load_error(f),
            "plug-in '" + f +
                "': Vecu_GetPluginApi(1) returned no descriptor: the plug-in does not support the host's "
                "ABI version 1");
}

TEST(AbiRefusal, WrongAbiVersion) {
  const std::string f = test_plugin("broken_wrong_version");
  EXPECT_EQ(load_error(f), "plug-in '" + f + "': ABI version mismatch: host has 1, plug-in has 99");
}

TEST(AbiRefusal, DescriptorTooSmall) {
  const std::string f = test_plugin("broken_small_struct");
  EXPECT_EQ(load_error(f), "plug-in '" + f + "': descriptor struct_size is 24 bytes; ABI version 1 needs " +
                               std::to_string(VECU_PLUGIN_API_SIZE_BASE) + " at least");
}

TEST(AbiRefusal, MissingFunction) {
  const std::string f = test_plugin("broken_missing_function");
  EXPECT_EQ(load_error(f),
            "plug-in '" + f + "': descriptor lacks the function 'start_task', required by ABI version 1");
}

TEST(AbiRefusal, NoName) {
  const std::string f = test_plugin("broken_no_name");
  EXPECT_EQ(load_error(f), "plug-in '" + f + "': descriptor has no name");
}

TEST(AbiRefusal, CreateThatFailsGivesThePluginsMessage) {
  const std::string f = test_plugin("broken_create_fails");
  EXPECT_EQ(create_error(f), "plug-in '" + f + "': create failed (status 5): license check failed");
}

TEST(AbiRefusal, AnInvalidDeclarationRefusesThePlugin) {
  const std::string f = test_plugin("broken_bad_declaration");
  EXPECT_EQ(create_error(f), "plug-in '" + f + "': declared an invalid interface: port name 'u' is declared twice");
}

TEST(AbiRefusal, TheBrokenSourceWithoutDefectsLoads) {
  // The control for the cases above: the same source, built without a defect, is accepted.
  const std::string f = test_plugin("broken_none");
  EXPECT_EQ(create_error(f), "no error");
}

TEST(AbiRefusal, DescriptorChecksInOrder) {
  Vecu_PluginApi api{};
  api.struct_size = 4;
  EXPECT_EQ(check_descriptor(&api, 1).value(), "descriptor struct_size is 4 bytes, too small to hold an ABI version");
  api.struct_size = sizeof api;
  api.abi_version = 2;
  EXPECT_EQ(check_descriptor(&api, 1).value(), "ABI version mismatch: host has 1, plug-in has 2");
  api.abi_version = 1;
  api.name = "x";
  EXPECT_EQ(check_descriptor(&api, 1).value(), "descriptor has no version");
  api.version = "1";
  EXPECT_EQ(check_descriptor(&api, 1).value(), "descriptor lacks the function 'create', required by ABI version 1");
}

TEST(AbiRefusal, InAScenarioTheMessageCarriesTheLocationAndExitsAsAnInputError) {
  const std::string f = test_plugin("broken_wrong_version");
  const std::string text = "[simulation]\nstop_time = \"10ms\"\n\n[[vecu]]\nname = \"v\"\nplugin = \"" + f + "\"\n";
  const std::string message = testing::build_error(text, errc::plugin_load);
  EXPECT_EQ(message, "test.toml:6:10: error: [[vecu]] 'v': plug-in '" + f +
                         "': ABI version mismatch: host has 1, plug-in has 99");
  EXPECT_TRUE(is_input_error(make_error_code(errc::plugin_load)));
}

// Only the entry symbol leaves a plug-in: nothing of the SDK or of the application can clash
// with another plug-in or with the host.
TEST(AbiRefusal, PluginsExportOnlyTheEntrySymbol) {
  for (const std::string& f : {std::string(VECUSIM_BINARY_DIR) + "/lib/recuperation_control.so",
                               std::string(VECUSIM_BINARY_DIR) + "/lib/brake_actuation.so", test_plugin("com_probe"),
                               test_plugin("global_counter")}) {
    FILE* pipe = ::popen(("nm -D --defined-only " + f + " 2>&1").c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string out;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    ::pclose(pipe);
    EXPECT_NE(out.find(" T Vecu_GetPluginApi\n"), std::string::npos) << f << ":\n" << out;
    const auto lines = std::count(out.begin(), out.end(), '\n');
    EXPECT_EQ(lines, 1) << f << " exports more than the entry symbol:\n" << out;
  }
}

}  // namespace
}  // namespace vecusim::vecu
