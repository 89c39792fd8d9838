// SPDX-License-Identifier: Apache-2.0
// evasion: command-line client. Runs the api handlers in-process, or sends the same request
// to an evasion-server over gRPC with --server HOST:PORT; output and exit codes are the
// same either way (see util.h for the exit-code and one-line-error convention).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "api/batch_json.h"
#include "api/handlers.h"
#include "api/json.h"
#include "client/backend.h"
#include "client/experiment_cmd.h"
#include "client/generate.h"
#include "client/path_cmd.h"
#include "client/render.h"
#include "client/table.h"
#include "client/util.h"
#include "google/rpc/error_details.pb.h"

namespace evasion::cli {
namespace {

struct GlobalFlags {
  std::string server;                                 // empty: in-process
  std::string tls_ca, tls_cert, tls_key, token_file;  // remote calls only
  double timeout = 30.0;
  std::string format = "json";
  bool pretty = false;
  std::string lb = "pick_first";  // --lb: gRPC load-balancing policy for --server
};

absl::Status CheckFlags(const GlobalFlags& flags) {
  if (absl::Status s = ValidateTimeout(flags.timeout); !s.ok()) return s;
  if (!flags.server.empty()) return ValidateServer(flags.server);
  if (!flags.tls_ca.empty() || !flags.tls_cert.empty() || !flags.tls_key.empty() ||
      !flags.token_file.empty()) {
    return absl::InvalidArgumentError(
        "--tls-ca, --tls-cert, --tls-key and --token-file need --server HOST:PORT");
  }
  return absl::OkStatus();
}

absl::StatusOr<RemoteTarget> Remote(const GlobalFlags& flags) {
  absl::StatusOr<RemoteTarget> target =
      LoadRemoteTarget(flags.server, flags.tls_ca, flags.tls_cert, flags.tls_key, flags.token_file,
                       std::getenv("EVASION_TOKEN"));
  if (target.ok()) target->lb_policy = flags.lb;
  return target;
}

absl::StatusOr<std::unique_ptr<Backend>> MakeBackend(const GlobalFlags& flags) {
  if (flags.server.empty()) return MakeLocalBackend(api::Limits{}, flags.timeout);
  absl::StatusOr<RemoteTarget> target = Remote(flags);
  if (!target.ok()) return target.status();
  return MakeRemoteBackend(*target, flags.timeout);
}

std::string Json(const google::protobuf::Message& message, bool pretty) {
  std::string out = api::ToJson(message, pretty);
  if (out.empty() || out.back() != '\n') out += '\n';
  return out;
}

// The line of one batch item: {"index": "i", "result": {...}} (the item's proto3 JSON), or
// {"index": "i", "error": {"code", "message", "field"}}, as POST /v1/strategy:batch
// answers.
std::string BatchItemLine(const v1::ComputeStrategyBatchItem& item) {
  if (!item.has_error()) return api::ToJson(item) + "\n";
  std::string field;
  for (const google::protobuf::Any& detail : item.error().details()) {
    google::rpc::BadRequest bad;
    if (detail.UnpackTo(&bad) && bad.field_violations_size() > 0) {
      field = bad.field_violations(0).field();
    }
  }
  const std::string error =
      api::JsonObject()
          .Add("code", absl::StatusCodeToString(static_cast<absl::StatusCode>(item.error().code())))
          .Add("message", item.error().message())
          .Add("field", field)
          .Finish();
  return absl::StrCat("{\"index\":\"", item.index(), "\",\"error\":", error, "}\n");
}

// strategy --input FILE.ndjson: one ComputeStrategyRequest a line, sent as one batch
// (remote: one ComputeStrategyBatch stream); one output line per item, in order. A line
// that is no request is bad input (exit 2, naming the line) before anything is sent; an
// item that fails is printed as its error line, and the exit status is then its code's.
absl::Status RunStrategyBatch(const GlobalFlags& flags, const std::string& input) {
  if (absl::Status s = CheckFlags(flags); !s.ok()) return s;
  if (flags.format == "table") {
    return absl::InvalidArgumentError(
        "--format table is not available with an .ndjson --input (it prints one JSON line an "
        "item)");
  }
  absl::StatusOr<std::string> text = ReadInput(input);
  if (!text.ok()) return text.status();
  absl::StatusOr<std::vector<api::BatchItemText>> lines =
      api::SplitJsonLines(*text, std::numeric_limits<int64_t>::max(), "");
  if (!lines.ok()) return lines.status();
  if (lines->empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--input ", input, " has no request (one JSON object a line)"));
  }
  std::vector<v1::ComputeStrategyRequest> requests(lines->size());
  for (std::size_t i = 0; i < lines->size(); ++i) {
    if (absl::Status s = api::ParseJson((*lines)[i].text, &requests[i]); !s.ok()) {
      return absl::Status(
          s.code(), absl::StrCat("--input ", input, " line ", (*lines)[i].line, ": ", s.message()));
    }
  }
  absl::StatusOr<std::unique_ptr<Backend>> backend = MakeBackend(flags);
  if (!backend.ok()) return backend.status();
  std::size_t failed = 0;
  absl::Status first_failure;
  const absl::Status call =
      (**backend).ComputeStrategyBatch(requests, [&](const v1::ComputeStrategyBatchItem& item) {
        const std::string line = BatchItemLine(item);
        std::fwrite(line.data(), 1, line.size(), stdout);
        if (item.has_error() && failed++ == 0) {
          const std::size_t i = static_cast<std::size_t>(item.index());
          first_failure =
              absl::Status(static_cast<absl::StatusCode>(item.error().code()),
                           absl::StrCat("line ", i < lines->size() ? (*lines)[i].line : 0, ": ",
                                        item.error().message()));
        }
      });
  std::fflush(stdout);
  if (!call.ok()) return call;
  if (failed == 0) return absl::OkStatus();
  return absl::Status(first_failure.code(),
                      absl::StrCat(failed, " of ", requests.size(), " items failed; the first, ",
                                   first_failure.message()));
}

// strategy | intercept-time | upper-bound | capture-tour: JSON request in, response out.
// `adjust` (optional) applies the subcommand's own flags to the parsed request.
template <typename Request, typename Response>
absl::Status RunRpc(const GlobalFlags& flags, const std::string& input,
                    absl::StatusOr<Response> (Backend::*method)(const Request&),
                    const std::function<void(Request&)>& adjust = nullptr) {
  if (absl::Status s = CheckFlags(flags); !s.ok()) return s;
  absl::StatusOr<std::string> text = ReadInput(input);
  if (!text.ok()) return text.status();
  Request request;
  if (absl::Status s = api::ParseJson(*text, &request); !s.ok()) return s;
  if (adjust) adjust(request);
  absl::StatusOr<std::unique_ptr<Backend>> backend = MakeBackend(flags);
  if (!backend.ok()) return backend.status();
  absl::StatusOr<Response> response = ((**backend).*method)(request);
  if (!response.ok()) return response.status();
  const std::string out =
      flags.format == "table" ? TableFor(*response) : Json(*response, flags.pretty);
  return WriteOutput("-", out);
}

absl::Status RunHealth(const GlobalFlags& flags, const std::string& service) {
  if (flags.server.empty()) {
    return absl::InvalidArgumentError("health needs --server HOST:PORT");
  }
  if (absl::Status s = CheckFlags(flags); !s.ok()) return s;
  absl::StatusOr<RemoteTarget> target = Remote(flags);
  if (!target.ok()) return target.status();
  absl::StatusOr<std::string> status = CheckHealth(*target, service, flags.timeout);
  if (!status.ok()) return status.status();
  if (*status != "SERVING") {
    return absl::UnavailableError(absl::StrCat("server ", flags.server, " reports ", *status,
                                               " for service '", service, "'"));
  }
  if (flags.format == "table") return WriteOutput("-", *status + "\n");
  api::JsonObject json(flags.pretty ? api::JsonObject::Style::kPretty
                                    : api::JsonObject::Style::kCompact);
  json.Add("server", flags.server).Add("service", service).Add("status", *status);
  return WriteOutput("-", json.Finish() + "\n");
}

struct GenerateFlags {
  GenerateOptions options;
  std::string algorithm = "unspecified";
  std::string pursuit = "unspecified";
  std::string out = "-";
};

absl::Status RunGenerate(const GlobalFlags& flags, GenerateFlags g) {
  if (flags.format == "table") {
    return absl::InvalidArgumentError(
        "--format table is not available for generate (it writes a JSON request)");
  }
  absl::StatusOr<v1::Algorithm> algorithm = ParseAlgorithmName(g.algorithm);
  if (!algorithm.ok()) return algorithm.status();
  absl::StatusOr<v1::Pursuit> pursuit = ParsePursuitName(g.pursuit);
  if (!pursuit.ok()) return pursuit.status();
  g.options.algorithm = *algorithm;
  g.options.pursuit = *pursuit;
  absl::StatusOr<v1::ComputeStrategyRequest> request = GenerateRequest(g.options);
  if (!request.ok()) return request.status();
  return WriteOutput(g.out, Json(*request, flags.pretty));
}

// `evasion render`'s one path: parses `text` as the method's request, asks the backend,
// draws the answer with `render` and writes the SVG to `out`.
template <typename Request, typename Response, typename Render>
absl::Status Draw(const std::string& text, Backend& backend,
                  absl::StatusOr<Response> (Backend::*method)(const Request&),
                  const RenderOptions& options, const std::string& out, Render render) {
  Request request;
  if (absl::Status s = api::ParseJson(text, &request); !s.ok()) return s;
  absl::StatusOr<Response> response = (backend.*method)(request);
  if (!response.ok()) return response.status();
  absl::StatusOr<std::string> svg = render(request, *response, options);
  if (!svg.ok()) return svg.status();
  return WriteOutput(out, *svg);
}

absl::Status RunRender(const GlobalFlags& flags, const std::string& input, const std::string& out,
                       const std::string& y_scale) {
  if (absl::Status s = CheckFlags(flags); !s.ok()) return s;
  absl::StatusOr<std::string> text = ReadInput(input);
  if (!text.ok()) return text.status();
  RenderOptions options;
  options.symlog_y = y_scale == "symlog";
  absl::StatusOr<std::unique_ptr<Backend>> made = MakeBackend(flags);
  if (!made.ok()) return made.status();
  std::unique_ptr<Backend> backend = *std::move(made);
  // A PlanCaptureRequest (it has "pursuers") draws the plan; else a strategy.
  if (text->find("\"pursuers\"") != std::string::npos) {
    return Draw(*text, *backend, &Backend::PlanCapture, options, out,
                [](const auto& q, const auto& r, const RenderOptions& o) {
                  return RenderPlanSvg(q, r, o);
                });
  }
  return Draw(
      *text, *backend, &Backend::ComputeStrategy, options, out,
      [](const auto& q, const auto& r, const RenderOptions& o) { return RenderSvg(q, r, o); });
}

int Fail(int code, const std::string& message) {
  std::cout.flush();
  std::cerr << "evasion: " << OneLine(message) << std::endl;
  return code;
}

// The flags every subcommand reads (they may follow the subcommand).
void AddGlobalFlags(CLI::App& app, GlobalFlags& flags) {
  app.add_option("--server", flags.server,
                 "HOST:PORT of an evasion-server; without it everything runs in-process");
  app.add_option("--tls-ca", flags.tls_ca,
                 "PEM CA to trust the server: TLS instead of plaintext (with --server)");
  app.add_option("--tls-cert", flags.tls_cert,
                 "PEM client certificate for mutual TLS (with --tls-key and --server)");
  app.add_option("--tls-key", flags.tls_key, "PEM private key of --tls-cert");
  app.add_option("--token-file", flags.token_file,
                 "file whose first line is a bearer token (else env EVASION_TOKEN)");
  app.add_option("--timeout", flags.timeout, "deadline in seconds for every call")
      ->capture_default_str();
  app.add_option("--format", flags.format, "output format")
      ->check(CLI::IsMember({"json", "table"}))
      ->capture_default_str();
  app.add_flag("--pretty", flags.pretty, "indent JSON output");
  app.add_option("--lb", flags.lb,
                 "with --server: round_robin spreads calls over every address of the name "
                 "(e.g. --server dns:///evasion:50051, one address per replica) and retries "
                 "UNAVAILABLE on another; pick_first uses one address")
      ->check(CLI::IsMember({"pick_first", "round_robin"}))
      ->capture_default_str();
}

// CLI11 reports a mistyped subcommand only as "A subcommand is required"; this names it
// and the known ones. Empty when argv[1] is a flag or a known subcommand.
std::string UnknownSubcommand(CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return "";
  const std::string word = argv[1];
  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->check_name(word);
  }
  if (known) return "";
  return absl::StrCat("unknown subcommand '", word, "' (one of: ", names, ")");
}

int Main(int argc, char** argv) {
  CLI::App app{
      "evasion: cooperative evasion strategies for evaders translating in +Y at speeds in "
      "[u_min, u_max] against one unit-speed pursuer. JSON (proto3 mapping of evasion.v1) "
      "in, JSON out. Exit status: 0 ok, 2 bad input, 1 other failures.",
      "evasion"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand

  GlobalFlags flags;
  AddGlobalFlags(app, flags);

  std::function<absl::Status()> action;
  auto add_rpc = [&](const std::string& name, const std::string& help, auto method) {
    auto input = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand(name, help);
    sub->add_option("--input,-i", *input,
                    name == "strategy"
                        ? "JSON request file, or - for stdin; FILE.ndjson: one request a line, "
                          "sent as one batch (one output line per item, in order)"
                        : "JSON request file, or - for stdin")
        ->required();
    sub->callback([&flags, &action, input, method, name] {
      // strategy --input FILE.ndjson: many requests on one call.
      if (name == "strategy" && absl::EndsWith(*input, ".ndjson")) {
        action = [&flags, input] { return RunStrategyBatch(flags, *input); };
        return;
      }
      action = [&flags, input, method] { return RunRpc(flags, *input, method); };
    });
  };
  add_rpc("strategy", "ComputeStrategy: the evaders' speeds and the capture schedule",
          &Backend::ComputeStrategy);
  add_rpc("intercept-time", "InterceptTime: the schedule for given speeds",
          &Backend::InterceptTime);
  add_rpc("upper-bound", "UpperBound: the paper's fundamental limit on the total time",
          &Backend::UpperBound);
  {
    // capture-tour: also --time-limit, the request's time_limit_seconds (the handler or the
    // server validates it, naming that field).
    auto input = std::make_shared<std::string>();
    auto time_limit = std::make_shared<std::optional<double>>();
    CLI::App* sub = app.add_subcommand(
        "capture-tour", "CaptureTour: the bound's capture tour (TMHP of each speed group)");
    sub->add_option("--input,-i", *input, "JSON request file, or - for stdin")->required();
    sub->add_option("--time-limit", *time_limit,
                    "wall-time budget of the call in seconds (sets time_limit_seconds)");
    sub->callback([&flags, &action, input, time_limit] {
      action = [&flags, input, time_limit] {
        return RunRpc<v1::CaptureTourRequest, v1::CaptureTourResponse>(
            flags, *input, &Backend::CaptureTour, [time_limit](v1::CaptureTourRequest& r) {
              if (time_limit->has_value()) r.set_time_limit_seconds(**time_limit);
            });
      };
    });
  }
  add_rpc("plan",
          "PlanCapture: which pursuer takes which evader, in which order (the pursuers' side)",
          &Backend::PlanCapture);

  GenerateFlags gen;
  CLI::App* generate =
      app.add_subcommand("generate", "write a random ComputeStrategyRequest (uniform in a square)");
  generate->add_option("--n", gen.options.n, "number of evaders")->required();
  generate->add_option("--seed", gen.options.seed, "random seed (0 .. 2^64-1)")
      ->check([](const std::string& v) {
        return !v.empty() && v[0] == '-' ? "must be in 0 .. 2^64-1 (got " + v + ")" : std::string();
      })
      ->capture_default_str();
  generate->add_option("--side", gen.options.side, "side of the square [0, side]^2")
      ->capture_default_str();
  generate->add_option("--u-min", gen.options.u_min, "minimum evader speed")->capture_default_str();
  generate->add_option("--u-max", gen.options.u_max, "maximum evader speed")->capture_default_str();
  generate
      ->add_option("--algorithm", gen.algorithm,
                   "exact | seq-grec | greedy | random-sampling | exhaustive")
      ->capture_default_str();
  generate->add_option("--pursuit", gen.pursuit, "manhattan | euclidean")->capture_default_str();
  generate->add_option("--out,-o", gen.out, "output file, or - for stdout")->capture_default_str();
  generate->callback([&] { action = [&] { return RunGenerate(flags, gen); }; });

  std::string render_input, render_out, render_y_scale = "linear", render_figure;
  CooperationFigureOptions fig2;
  CLI::App* render = app.add_subcommand(
      "render",
      "compute a strategy (or, for a PlanCaptureRequest, a plan) and draw it as SVG (paths, "
      "tracks, intercepts; each pursuer of a plan in its own colour)");
  CLI::Option* render_in =
      render->add_option("--input,-i", render_input, "ComputeStrategyRequest JSON, or -");
  render
      ->add_option("--figure", render_figure,
                   "instead of --input: fig2, the paper's Fig. 2 (where two evaders "
                   "cooperate, from the closed forms; --u-min, --u-max)")
      ->check(CLI::IsMember({"fig2"}))
      ->excludes(render_in);
  render->add_option("--u-min", fig2.u_min, "with --figure fig2: minimum speed")
      ->capture_default_str();
  render->add_option("--u-max", fig2.u_max, "with --figure fig2: maximum speed")
      ->capture_default_str();
  render->add_option("--out,-o", render_out, "SVG file to write, or - for stdout")->required();
  render
      ->add_option("--y-scale", render_y_scale,
                   "linear, or symlog for captures that grow exponentially with n")
      ->check(CLI::IsMember({"linear", "symlog"}));
  render->callback([&] {
    action = [&]() -> absl::Status {
      if (!render_figure.empty()) {
        absl::StatusOr<std::string> svg = RenderCooperationFigure(fig2);
        if (!svg.ok()) return svg.status();
        return WriteOutput(render_out, *svg);
      }
      if (render_input.empty()) {
        return absl::InvalidArgumentError("render: --input is required (or --figure fig2)");
      }
      return RunRender(flags, render_input, render_out, render_y_scale);
    };
  });

  std::string health_service;
  CLI::App* health = app.add_subcommand("health", "grpc.health.v1 Check against --server");
  health->add_option("--service", health_service,
                     "service name to check (empty: the whole server)");
  health->callback([&] { action = [&] { return RunHealth(flags, health_service); }; });

  RegisterPathCommand(app, &flags.format, &flags.pretty);

  RegisterExperimentCommands(app);

  if (const std::string unknown = UnknownSubcommand(app, argc, argv); !unknown.empty()) {
    return Fail(kExitBadInput, unknown);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(kExitBadInput, e.what());
  } catch (const StatusError& e) {
    return Fail(ExitCodeFor(e.status()), std::string(e.status().message()));
  } catch (const CLI::Error& e) {
    return Fail(e.get_exit_code() != 0 ? e.get_exit_code() : kExitFailure, e.what());
  }
  if (!action) return kExitOk;  // a subcommand that did its work in its own callback
  const absl::Status status = action();
  if (!status.ok()) return Fail(ExitCodeFor(status), std::string(status.message()));
  return kExitOk;
}

}  // namespace
}  // namespace evasion::cli

int main(int argc, char** argv) {
  try {
    return evasion::cli::Main(argc, argv);
  } catch (const evasion::cli::StatusError& e) {
    return evasion::cli::Fail(evasion::cli::ExitCodeFor(e.status()),
                              std::string(e.status().message()));
  } catch (const std::exception& e) {
    return evasion::cli::Fail(evasion::cli::kExitFailure, e.what());
  }
}
