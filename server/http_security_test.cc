// SPDX-License-Identifier: Apache-2.0
// In-process tests of the HTTP port's security hooks (server/http_security.h) with
// certificates made by openssl at test time: TLS, mutual TLS (no certificate or one from
// another CA fails the handshake), a plaintext client on a TLS port, and the authorize
// hook (401 UNAUTHENTICATED on /v1/ routes; /healthz and /readyz stay open).
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "api/json.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/http_test_client.h"
#include "server/server_test_util.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;
using namespace evasion::server::testing;  // NOLINT

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CA, a server certificate for 127.0.0.1/localhost and a client certificate signed by
// it, and a second CA with its own client certificate; made once per test binary.
class Certificates {
 public:
  static const Certificates& Get() {
    static const Certificates* c = new Certificates();
    return *c;
  }
  std::string dir;
  bool ok = false;
  std::string Path(const std::string& name) const { return dir + "/" + name; }

 private:
  Certificates() {
    char tmpl[] = "/tmp/evasion-tls-XXXXXX";
    dir = mkdtemp(tmpl);
    const std::string d = dir;
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    std::ofstream(d + "/server.ext") << "subjectAltName=IP:127.0.0.1,DNS:localhost\n"
                                        "extendedKeyUsage=serverAuth\n";
    std::ofstream(d + "/client.ext") << "extendedKeyUsage=clientAuth\n";
    const std::string script =
        "set -e; cd " + d + "; exec 2>openssl.log; " + "openssl req -x509 " + key +
        " -keyout ca.key -out ca.crt -days 2 -subj /CN=test-ca; " + "openssl req -x509 " + key +
        " -keyout other-ca.key -out other-ca.crt -days 2 "
        "-subj /CN=other-ca; " +
        "openssl req " + key + " -keyout server.key -out server.csr -subj /CN=localhost; " +
        "openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial "
        "-out server.crt -days 2 -extfile server.ext; " +
        "openssl req " + key + " -keyout client.key -out client.csr -subj /CN=client; " +
        "openssl x509 -req -in client.csr -CA ca.crt -CAkey ca.key -CAcreateserial "
        "-out client.crt -days 2 -extfile client.ext; " +
        "openssl req " + key + " -keyout other.key -out other.csr -subj /CN=other; " +
        "openssl x509 -req -in other.csr -CA other-ca.crt -CAkey other-ca.key "
        "-CAcreateserial -out other.crt -days 2 -extfile client.ext";
    ok = std::system(("bash -c '" + script + "'").c_str()) == 0;
  }
};

class HttpSecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Certificates::Get().ok) << ReadFile(Certificates::Get().Path("openssl.log"));
  }

  const Certificates& certs() const { return Certificates::Get(); }

  HttpTlsConfig Tls(bool mutual) const {
    HttpTlsConfig t;
    t.cert_chain_pem = ReadFile(certs().Path("server.crt"));
    t.private_key_pem = ReadFile(certs().Path("server.key"));
    if (mutual) t.client_ca_pem = ReadFile(certs().Path("ca.crt"));
    return t;
  }

  void Start(HttpSecurity security) {
    ServerOptions o = TestOptions();
    o.http_security = std::move(security);
    server_ = StartServer(o);
  }

  HttpResult Call(const HttpClientTls* tls, const std::string& path,
                  const HttpHeaders& headers = {}) {
    HttpClient client("127.0.0.1", server_->http_port());
    client.set_read_timeout(10, 0);
    if (tls != nullptr) client.set_tls(*tls);
    if (path == "/healthz" || path == "/readyz") return client.Get(path, headers);
    return client.Post(path, headers, api::ToJson(SingleEvaderIntercept()), "application/json");
  }

  HttpClientTls Trusting() const { return {certs().Path("ca.crt"), "", ""}; }

  std::unique_ptr<EvasionServer> server_;
};

TEST_F(HttpSecurityTest, TlsServesEveryRouteToAClientThatTrustsTheCa) {
  HttpSecurity s;
  s.tls = Tls(false);
  Start(std::move(s));
  const HttpClientTls tls = Trusting();
  auto res = Call(&tls, "/v1/intercept-time");
  ASSERT_TRUE(res) << res.error;
  EXPECT_EQ(res->status, 200) << res->body;
  v1::InterceptTimeResponse got;
  ASSERT_TRUE(api::ParseJson(res->body, &got).ok());
  EXPECT_NEAR(got.total_time(), kSingleEvaderTime, 1e-12);
  auto health = Call(&tls, "/healthz");
  ASSERT_TRUE(health) << health.error;
  EXPECT_EQ(health->status, 200);
}

TEST_F(HttpSecurityTest, PlaintextClientOnATlsPortGetsNoAnswer) {
  HttpSecurity s;
  s.tls = Tls(false);
  Start(std::move(s));
  auto res = Call(nullptr, "/healthz");
  EXPECT_FALSE(res);
  // The server is still fine afterwards.
  const HttpClientTls tls = Trusting();
  EXPECT_TRUE(Call(&tls, "/healthz"));
}

TEST_F(HttpSecurityTest, ClientThatDoesNotTrustTheServerFailsTheHandshake) {
  HttpSecurity s;
  s.tls = Tls(false);
  Start(std::move(s));
  const HttpClientTls wrong{certs().Path("other-ca.crt"), "", ""};
  auto res = Call(&wrong, "/healthz");
  EXPECT_FALSE(res);
  EXPECT_EQ(res.error, "TLS handshake");
}

TEST_F(HttpSecurityTest, MutualTlsRequiresAClientCertificateFromTheCa) {
  HttpSecurity s;
  s.tls = Tls(true);
  Start(std::move(s));
  const HttpClientTls none = Trusting();
  EXPECT_FALSE(Call(&none, "/healthz"));
  const HttpClientTls other{certs().Path("ca.crt"), certs().Path("other.crt"),
                            certs().Path("other.key")};
  EXPECT_FALSE(Call(&other, "/healthz"));
  const HttpClientTls good{certs().Path("ca.crt"), certs().Path("client.crt"),
                           certs().Path("client.key")};
  auto res = Call(&good, "/v1/intercept-time");
  ASSERT_TRUE(res) << res.error;
  EXPECT_EQ(res->status, 200) << res->body;
}

TEST_F(HttpSecurityTest, AuthorizeHookGuardsV1RoutesOnly) {
  HttpSecurity s;
  std::atomic<int> asked{0};
  s.authorize = [&asked](std::string_view header) {
    ++asked;
    if (header == "Bearer s3cret") return absl::OkStatus();
    return absl::PermissionDeniedError(header.empty() ? "missing bearer token"
                                                      : "unknown bearer token");
  };
  Start(std::move(s));
  auto missing = Call(nullptr, "/v1/intercept-time");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 401);
  EXPECT_EQ(missing->get_header_value("WWW-Authenticate"), "Bearer");
  EXPECT_EQ(missing->body,
            R"({"code": "UNAUTHENTICATED", "message": "missing bearer token", "field": ""})");
  auto wrong = Call(nullptr, "/v1/intercept-time", {{"Authorization", "Bearer nope"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  EXPECT_THAT(wrong->body, HasSubstr("unknown bearer token"));
  auto good = Call(nullptr, "/v1/intercept-time", {{"Authorization", "Bearer s3cret"}});
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200) << good->body;
  EXPECT_EQ(asked.load(), 3);
  for (const char* open : {"/healthz", "/readyz"}) {
    auto res = Call(nullptr, open);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << open;
  }
  EXPECT_EQ(asked.load(), 3);  // probes never reach the hook
  EXPECT_EQ(Requests(server_->metrics(), "InterceptTime", "UNAUTHENTICATED", "http"), 2.0);
  EXPECT_EQ(Requests(server_->metrics(), "InterceptTime", "OK", "http"), 1.0);
}

TEST_F(HttpSecurityTest, UnusableCertificateIsAStartError) {
  ServerOptions o = TestOptions();
  o.http_security.tls = HttpTlsConfig{"not a certificate", "not a key", ""};
  EvasionServer server(o);
  const absl::Status s = server.Start();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("TLS"));
}

}  // namespace
}  // namespace evasion::server
