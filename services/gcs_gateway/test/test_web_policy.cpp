// The web monitor's request rules alone: request targets, file resolution under a real temp
// root (symlinks in and out, folders, a FIFO), Host and Origin headers.
#include "web_policy.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace fs = std::filesystem;
using dsaa::gcs::check_target;
using dsaa::gcs::kMaxSegments;
using dsaa::gcs::kMaxTargetBytes;
using dsaa::gcs::OriginPolicy;
using dsaa::gcs::parse_host_header;
using dsaa::gcs::parse_origin;
using dsaa::gcs::Refusal;
using dsaa::gcs::refusal_name;
using dsaa::gcs::resolve_under;

namespace {
Refusal why(const std::string& target) { return check_target(target).refusal; }
std::string path_of(const std::string& target) {
  const auto t = check_target(target);
  EXPECT_EQ(t.refusal, Refusal::kNone) << target << ": " << refusal_name(t.refusal);
  return t.path;
}
void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
}  // namespace

TEST(GcsWebTarget, PageFilesAndQueries) {
  EXPECT_EQ(path_of("/"), "index.html");
  EXPECT_EQ(path_of("/index.html"), "index.html");
  EXPECT_EQ(path_of("/vendor/d3.min.js"), "vendor/d3.min.js");
  EXPECT_EQ(path_of("/status.json?t=123"), "status.json");
  EXPECT_EQ(path_of("/monitor.js#x"), "monitor.js");
  EXPECT_EQ(path_of("/%6donitor.js"), "monitor.js");  // an encoded plain letter is that letter
  EXPECT_EQ(path_of("/a-b_c~d.e"), "a-b_c~d.e");
}

TEST(GcsWebTarget, EveryTraversalFormIsRefused) {
  // The report: a path starting with '/' after the first replaced the root.
  EXPECT_EQ(why("//etc/passwd"), Refusal::kEmptySegment);
  EXPECT_EQ(why("/vendor//d3.min.js"), Refusal::kEmptySegment);
  EXPECT_EQ(why("/vendor/"), Refusal::kEmptySegment);
  EXPECT_EQ(why("/../etc/passwd"), Refusal::kDotSegment);
  EXPECT_EQ(why("/vendor/../../etc/passwd"), Refusal::kDotSegment);
  EXPECT_EQ(why("/./index.html"), Refusal::kDotSegment);
  EXPECT_EQ(why("/vendor/.."), Refusal::kDotSegment);
  EXPECT_EQ(why("/%2e%2e/etc/passwd"), Refusal::kDotSegment);
  EXPECT_EQ(why("/%2E%2E/%2E%2E/etc/passwd"), Refusal::kDotSegment);
  EXPECT_EQ(why("/.%2e/etc/passwd"), Refusal::kDotSegment);
  EXPECT_EQ(why("/%2fetc%2fpasswd"), Refusal::kEncodedSeparator);
  EXPECT_EQ(why("/..%2f..%2fetc%2fpasswd"), Refusal::kEncodedSeparator);
  EXPECT_EQ(why("/%2Fetc/passwd"), Refusal::kEncodedSeparator);
  EXPECT_EQ(why("/..%5c..%5cetc%5cpasswd"), Refusal::kEncodedSeparator);
  EXPECT_EQ(why("/..\\..\\etc\\passwd"), Refusal::kBackslash);
  EXPECT_EQ(why("/\\etc\\passwd"), Refusal::kBackslash);
  EXPECT_EQ(why("/index.html%00.png"), Refusal::kNul);
  EXPECT_EQ(why(std::string("/index.html\0.png", 16)), Refusal::kNul);
  EXPECT_EQ(why("/index%0a.html"), Refusal::kControl);
  EXPECT_EQ(why("/index\x7f.html"), Refusal::kControl);
  // Decoded exactly once: "%252e%252e" is the name "%2e%2e", not "..".
  EXPECT_EQ(why("/%252e%252e/etc/passwd"), Refusal::kBadName);
  EXPECT_EQ(why("/%"), Refusal::kBadEscape);
  EXPECT_EQ(why("/%2"), Refusal::kBadEscape);
  EXPECT_EQ(why("/%zz"), Refusal::kBadEscape);
  EXPECT_EQ(why("/%%32%65"), Refusal::kBadEscape);
  EXPECT_EQ(why("/.git/config"), Refusal::kHidden);
  EXPECT_EQ(why("/vendor/.htaccess"), Refusal::kHidden);
  EXPECT_EQ(why("/C:/windows"), Refusal::kBadName);
  EXPECT_EQ(why("/a b"), Refusal::kBadName);
  EXPECT_EQ(why("/%c3%a9t%c3%a9"), Refusal::kBadName);  // UTF-8: not a page name
  EXPECT_EQ(why("http://127.0.0.1:8080/etc/passwd"), Refusal::kNotOriginForm);
  EXPECT_EQ(why("*"), Refusal::kNotOriginForm);
  EXPECT_EQ(why(""), Refusal::kNotOriginForm);
  EXPECT_EQ(why("etc/passwd"), Refusal::kNotOriginForm);
}

TEST(GcsWebTarget, LengthAndDepthAreCapped) {
  std::string ok = "/" + std::string(kMaxTargetBytes - 1, 'a');
  EXPECT_EQ(why(ok), Refusal::kNone);
  EXPECT_EQ(why(ok + "a"), Refusal::kTooLong);
  EXPECT_EQ(why("/" + std::string(100000, 'a')), Refusal::kTooLong);
  std::string deep;
  for (size_t i = 0; i < kMaxSegments; ++i) deep += "/d";
  EXPECT_EQ(why(deep), Refusal::kNone);
  EXPECT_EQ(why(deep + "/d"), Refusal::kTooDeep);
}

class GcsWebResolve : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("dsaa_web_policy_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    write(base_ / "root" / "index.html", "page");
    write(base_ / "root" / "vendor" / "d3.min.js", "d3");
    write(base_ / "secret.txt", "outside");
    fs::create_directory_symlink(base_, base_ / "root" / "up");               // a folder out of the root
    fs::create_symlink(base_ / "secret.txt", base_ / "root" / "secret.txt");  // a file out of the root
    fs::create_symlink(base_ / "root" / "vendor" / "d3.min.js", base_ / "root" / "d3.js");  // stays inside
    fs::create_symlink(base_ / "missing", base_ / "root" / "dangling");
    ASSERT_EQ(::mkfifo((base_ / "root" / "fifo").c_str(), 0600), 0);
    root_ = fs::canonical(base_ / "root");
  }
  void TearDown() override { fs::remove_all(base_); }
  Refusal why(const std::string& rel) { return resolve_under(root_, rel).refusal; }
  fs::path base_, root_;
};

TEST_F(GcsWebResolve, FilesInsideTheRoot) {
  EXPECT_EQ(resolve_under(root_, "index.html").file, root_ / "index.html");
  EXPECT_EQ(resolve_under(root_, "vendor/d3.min.js").file, root_ / "vendor" / "d3.min.js");
  // A symlink whose target is inside the root is served as that target.
  EXPECT_EQ(resolve_under(root_, "d3.js").file, root_ / "vendor" / "d3.min.js");
}

TEST_F(GcsWebResolve, SymlinksOutFoldersAndSpecialFilesAreRefused) {
  EXPECT_EQ(why("secret.txt"), Refusal::kOutsideRoot);
  EXPECT_EQ(why("up/secret.txt"), Refusal::kOutsideRoot);
  EXPECT_EQ(why("up/root/index.html"), Refusal::kNone);  // out and back in: the canonical path is inside
  EXPECT_EQ(why("dangling"), Refusal::kNotFound);
  EXPECT_EQ(why("nothing.html"), Refusal::kNotFound);
  EXPECT_EQ(why("vendor"), Refusal::kNotRegular);
  EXPECT_EQ(why("fifo"), Refusal::kNotRegular);
  EXPECT_EQ(why(""), Refusal::kNotRegular);  // the root itself
  // A sibling whose name starts with the root's ("root2" vs "root") is not under it.
  write(base_ / "root2" / "x.txt", "x");
  fs::create_directory_symlink(base_ / "root2", root_ / "r2");
  EXPECT_EQ(why("r2/x.txt"), Refusal::kOutsideRoot);
}

TEST(GcsWebOrigin, ParsesHostsAndOrigins) {
  auto h = parse_host_header("127.0.0.1:8080");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->host, "127.0.0.1");
  EXPECT_EQ(h->port, 8080);
  EXPECT_EQ(parse_host_header("LocalHost")->port, 80);
  EXPECT_EQ(parse_host_header("LocalHost")->host, "localhost");
  EXPECT_EQ(parse_host_header("[::1]:9000")->host, "::1");
  EXPECT_FALSE(parse_host_header(""));
  EXPECT_FALSE(parse_host_header("a:b"));
  EXPECT_FALSE(parse_host_header("a:0"));
  EXPECT_FALSE(parse_host_header("a:65536"));
  EXPECT_FALSE(parse_host_header("a:"));
  EXPECT_FALSE(parse_host_header("a b"));
  EXPECT_FALSE(parse_host_header("[::1"));
  auto o = parse_origin("HTTPS://Gcs.Example");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->scheme, "https");
  EXPECT_EQ(o->host, "gcs.example");
  EXPECT_EQ(o->port, 443);
  EXPECT_FALSE(parse_origin("null"));
  EXPECT_FALSE(parse_origin("ftp://x"));
  EXPECT_FALSE(parse_origin("http://x/path"));
  EXPECT_FALSE(parse_origin("http://user@x"));
  EXPECT_FALSE(parse_origin("http://"));
  EXPECT_THROW(OriginPolicy({"http://ok", "evil.example"}), std::invalid_argument);
}

TEST(GcsWebOrigin, SameOriginByDefault) {
  const OriginPolicy p;
  EXPECT_TRUE(p.origin_allowed("http://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_TRUE(p.origin_allowed("http://localhost:8080", "localhost:8080"));
  EXPECT_TRUE(p.origin_allowed("", "127.0.0.1:8080"));  // no Origin: not a browser
  EXPECT_FALSE(p.origin_allowed("http://evil.example", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("http://127.0.0.1:8081", "127.0.0.1:8080"));  // another local page
  EXPECT_FALSE(p.origin_allowed("https://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("http://localhost:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("null", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("http://127.0.0.1:8080", "bad host"));
}

TEST(GcsWebOrigin, AllowListAddsOriginsAndTheirHosts) {
  const OriginPolicy p({"http://gcs.lan:8080", "https://ops.example"});
  EXPECT_TRUE(p.origin_allowed("https://ops.example", "127.0.0.1:8080"));
  EXPECT_TRUE(p.origin_allowed("https://ops.example:443", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("http://ops.example", "127.0.0.1:8080"));
  EXPECT_FALSE(p.origin_allowed("http://evil.example", "127.0.0.1:8080"));
  EXPECT_TRUE(p.host_allowed("gcs.lan:8080", "192.168.1.5", false));
}

TEST(GcsWebOrigin, HostMustNameThisServer) {
  const OriginPolicy p;
  EXPECT_TRUE(p.host_allowed("127.0.0.1:8080", "127.0.0.1", true));
  EXPECT_TRUE(p.host_allowed("localhost:8080", "127.0.0.1", true));
  EXPECT_TRUE(p.host_allowed("[::1]:8080", "::1", true));
  EXPECT_TRUE(p.host_allowed("192.168.1.5:8080", "192.168.1.5", false));
  EXPECT_FALSE(p.host_allowed("localhost:8080", "192.168.1.5", false));
  // DNS rebinding: the attacker's name resolved to this address; Origin equals Host, so only
  // the Host check stops it.
  EXPECT_FALSE(p.host_allowed("evil.example:8080", "127.0.0.1", true));
  EXPECT_FALSE(p.host_allowed("", "127.0.0.1", true));
}
