// relayplan-dispatch: a reference VDA 5050 2.0 master control for one plan
// (issue 14). It reads a plan (relayctl plan --json output), waits until
// every vehicle with tasks has reported a state, publishes each vehicle's
// first order on <interface>/v2/<manufacturer>/<serial>/order, follows the
// vehicles' state messages and releases their next nodes by order updates
// when the task graph's dependencies have ended (core/vda5050/
// fleet_release.h). Each release is logged on stderr; at the end one JSON
// line on stdout reports the planned and realised mission time, the order
// updates per vehicle and the dispatcher's CPU time.
//
// Exit codes: 0 the plan ran to its end; 1 a failure (a vehicle rejected an
// order, an action failed, the broker refused us); 2 bad input; 3 --timeout-s
// passed first; 4 stopped by SIGTERM or SIGINT first.
#include <mosquitto.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/mission/plan.h"
#include "core/vda5050/fleet_release.h"
#include "dispatch/vehicle_state.h"
#include "proto/api/json.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"
#include "proto/api/vda5050_orders.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::dispatch {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitTimeout = 3;
constexpr int kExitStopped = 4;

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

constexpr char kUsage[] =
    "usage: relayplan-dispatch --plan PLAN.json [options]\n"
    "  --plan FILE            relayctl plan --json output (a PlanDeploymentResponse)\n"
    "  --broker-host HOST     MQTT broker (default 127.0.0.1)\n"
    "  --broker-port PORT     (default 1883)\n"
    "  --username USER        MQTT user name; the password is read from $RELAYPLAN_MQTT_PASSWORD\n"
    "  --tls-ca FILE          connect with TLS, trusting this CA file\n"
    "  --interface-name NAME  the topics' interface name (default uagv)\n"
    "  --manufacturer NAME    the vehicles' manufacturer (default relayplan)\n"
    "  --serial ROBOT=SERIAL  the serial number of a robot of the plan (repeatable; default: the robot id)\n"
    "  --map-id ID            nodePosition.mapId (default: the plan's map digest)\n"
    "  --service-action TYPE  the actionType of a service (default serve)\n"
    "  --time-scale K         plan seconds per wall second, for simulated vehicles with a time lapse (default 1)\n"
    "  --timeout-s T          give up after T wall seconds (default 3600)\n"
    "  --realised-out FILE    write the realised plan (PlanDeploymentResponse JSON) when the plan has ended\n"
    "exit codes: 0 done, 1 failure, 2 bad input, 3 timeout, 4 stopped by SIGTERM/SIGINT\n";

struct Options {
  std::string plan_path;
  std::string host = "127.0.0.1";
  int port = 1883;
  std::string username;
  std::string tls_ca;
  std::string interface_name = "uagv";
  std::string manufacturer = "relayplan";
  std::map<std::string, std::string> serials;
  std::string map_id;
  std::string service_action = "serve";
  double time_scale = 1.0;
  double timeout_s = 3600.0;
  std::string realised_out;
};

absl::StatusOr<Options> ParseOptions(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(kExitOk);
    }
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(flag, ": needs a value (see --help)"));
    const std::string value = argv[++i];
    if (flag == "--plan") {
      options.plan_path = value;
    } else if (flag == "--broker-host") {
      options.host = value;
    } else if (flag == "--broker-port") {
      if (!absl::SimpleAtoi(value, &options.port) || options.port < 1 || options.port > 65535) {
        return absl::InvalidArgumentError("--broker-port: must be a port number in [1, 65535]");
      }
    } else if (flag == "--username") {
      options.username = value;
    } else if (flag == "--tls-ca") {
      options.tls_ca = value;
    } else if (flag == "--interface-name") {
      options.interface_name = value;
    } else if (flag == "--manufacturer") {
      options.manufacturer = value;
    } else if (flag == "--serial") {
      const size_t eq = value.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) {
        return absl::InvalidArgumentError("--serial: expected ROBOT=SERIAL");
      }
      options.serials[value.substr(0, eq)] = value.substr(eq + 1);
    } else if (flag == "--map-id") {
      options.map_id = value;
    } else if (flag == "--service-action") {
      options.service_action = value;
    } else if (flag == "--time-scale") {
      if (!absl::SimpleAtod(value, &options.time_scale) || !(options.time_scale > 0.0) ||
          options.time_scale > 1e6) {
        return absl::InvalidArgumentError("--time-scale: must be a number in (0, 1e6]");
      }
    } else if (flag == "--timeout-s") {
      if (!absl::SimpleAtod(value, &options.timeout_s) || !(options.timeout_s > 0.0) || options.timeout_s > 1e7) {
        return absl::InvalidArgumentError("--timeout-s: must be a number of seconds in (0, 1e7]");
      }
    } else if (flag == "--realised-out") {
      options.realised_out = value;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(flag, ": unknown flag (see --help)"));
    }
  }
  if (options.plan_path.empty()) return absl::InvalidArgumentError("--plan: required");
  // Topic levels must not hold MQTT wildcards or separators.
  for (const auto& [name, text] : {std::pair<const char*, const std::string*>{"--interface-name", &options.interface_name},
                                   {"--manufacturer", &options.manufacturer}}) {
    if (text->empty() || text->find_first_of("/+#") != std::string::npos) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": must be non-empty, without '/', '+' or '#'"));
    }
  }
  return options;
}

std::string ReadFile(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void Log(const std::string& line) { std::cerr << "relayplan-dispatch: " << line << std::endl; }

class Dispatcher {
 public:
  Dispatcher(const Options& options, relayplan::v1::PlanDeploymentResponse response, Plan plan,
             vda5050::FleetRelease release)
      : options_(options),
        response_(std::move(response)),
        plan_(std::move(plan)),
        release_(std::move(release)),
        online_(release_.orders().size(), false),
        header_ids_(release_.orders().size(), 0),
        base_ends_(release_.orders().size()),
        last_publish_(release_.orders().size()) {
    for (size_t o = 0; o < release_.orders().size(); ++o) {
      const std::string& robot = release_.orders()[o].robot_id;
      auto it = options_.serials.find(robot);
      serials_.push_back(it == options_.serials.end() ? robot : it->second);
      order_of_serial_[serials_.back()] = static_cast<int>(o);
    }
  }

  absl::Status CheckSerials() const {
    for (const auto& [robot, serial] : options_.serials) {
      bool known = false;
      for (const vda5050::Order& order : release_.orders()) known = known || order.robot_id == robot;
      if (!known) return absl::InvalidArgumentError(absl::StrCat("--serial: ", robot, " is no robot with tasks"));
    }
    // Every serial is a topic level, also a robot id used as its serial.
    for (const std::string& serial : serials_) {
      if (serial.empty() || serial.find_first_of("/+#") != std::string::npos) {
        return absl::InvalidArgumentError(absl::StrCat("--serial: the serial \"", serial,
                                                       "\" must be non-empty, without '/', '+' or '#' "
                                                       "(name one with --serial ROBOT=SERIAL)"));
      }
    }
    if (order_of_serial_.size() != serials_.size()) return absl::InvalidArgumentError("--serial: serials repeat");
    return absl::OkStatus();
  }

  std::string StateTopicFilter() const {
    return absl::StrCat(options_.interface_name, "/v2/", options_.manufacturer, "/+/state");
  }

  void OnConnected(mosquitto* mosq) {
    mosq_ = mosq;
    const std::string filter = StateTopicFilter();
    const int rc = mosquitto_subscribe(mosq, nullptr, filter.c_str(), 0);
    if (rc != MOSQ_ERR_SUCCESS) Fail(absl::StrCat("subscribe ", filter, ": ", mosquitto_strerror(rc)));
    Log(absl::StrCat("connected to ", options_.host, ":", options_.port, ", waiting for ",
                     release_.orders().size(), " vehicles on ", filter));
  }

  void OnMessage(const mosquitto_message& message) {
    if (message.payloadlen <= 0) return;
    const std::string topic = message.topic;
    const std::string payload(static_cast<const char*>(message.payload), message.payloadlen);
    absl::StatusOr<VehicleState> state = ParseVehicleState(payload);
    if (!state.ok()) {
      Log(absl::StrCat("ignored a state on ", topic, ": ", state.status().message()));
      return;
    }
    ++states_received_;
    auto it = order_of_serial_.find(state->serial_number);
    if (it == order_of_serial_.end()) return;  // a vehicle this plan does not use
    const int o = it->second;
    if (!online_[o]) {
      online_[o] = true;
      ++online_count_;
      const Point2 start = release_.orders()[o].nodes.front().position;
      if (state->has_position && Distance(start, Point2{state->x, state->y}) > 0.5) {
        Log(absl::StrFormat("vehicle %s reports (%.2f, %.2f), %.2f m from its start node", serials_[o], state->x,
                            state->y, Distance(start, Point2{state->x, state->y})));
      }
      if (online_count_ == static_cast<int>(online_.size())) StartMission();
      return;
    }
    if (!started_) return;
    const vda5050::Order& order = release_.orders()[o];
    for (const VehicleError& error : state->errors) {
      if (error.error_level == "FATAL" || error.error_type.find("order") != std::string::npos ||
          error.error_type.find("validation") != std::string::npos) {
        Fail(absl::StrCat("vehicle ", serials_[o], " reports ", error.error_type, " (", error.error_level,
                          "): ", error.error_description));
        return;
      }
    }
    if (state->order_id != order.order_id || state->order_update_id < order.order_update_id) {
      ResendIfLost(o, *state);
      if (state->order_id != order.order_id) return;
    }
    const double now = Now();
    for (const ActionState& action : state->action_states) {
      if (action.action_status == "FAILED") {
        Fail(absl::StrCat("vehicle ", serials_[o], ": action ", action.action_id, " FAILED"));
        return;
      }
      if (action.action_status == "FINISHED") {
        if (absl::Status status = release_.ActionFinished(o, action.action_id, now); !status.ok()) {
          Log(std::string(status.message()));
        }
      }
    }
    if (!state->last_node_id.empty()) {
      if (absl::Status status = release_.NodeReached(o, state->last_node_id, state->last_node_sequence_id, now);
          !status.ok()) {
        Log(std::string(status.message()));
      }
    }
    AdvanceAndPublish(now);
  }

  // Orders go out with QoS 0: when a vehicle still reports an older order or
  // orderUpdateId some seconds after the last publication, the order (or an
  // update stitched on the base the vehicle has) is sent again under the
  // current orderUpdateId.
  void ResendIfLost(int o, const VehicleState& state) {
    constexpr std::chrono::seconds kPatience{3};
    if (std::chrono::steady_clock::now() - last_publish_[o] < kPatience) return;
    const vda5050::Order& order = release_.orders()[o];
    size_t first_node = 0;
    if (state.order_id == order.order_id) {
      if (state.order_update_id < 0 || static_cast<size_t>(state.order_update_id) >= base_ends_[o].size()) return;
      first_node = base_ends_[o][state.order_update_id];
    }
    Log(absl::StrFormat("resend to vehicle %s: it reports order %s update %d, the current one is update %d",
                        serials_[o], state.order_id, state.order_update_id, order.order_update_id));
    ++resends_;
    Publish(o, first_node);
  }

  void StartMission() {
    started_ = true;
    start_ = std::chrono::steady_clock::now();
    cpu_at_start_ = CpuSeconds();
    Log(absl::StrCat("all ", online_.size(), " vehicles online; sending the first orders"));
    for (size_t o = 0; o < release_.orders().size(); ++o) Publish(static_cast<int>(o), 0);
  }

  void AdvanceAndPublish(double now) {
    const std::vector<vda5050::FleetRelease::Update> updates = release_.Advance(now);
    if (updates.empty()) return;
    std::map<int, std::vector<int>> released_by_robot;
    for (int task : release_.last_released()) released_by_robot[plan_.tasks[task].robot].push_back(task);
    for (const vda5050::FleetRelease::Update& update : updates) {
      const vda5050::Order& order = release_.orders()[update.order];
      Log(absl::StrFormat("release t=%.1fs vehicle=%s tasks=[%s] orderUpdateId=%d nodes=%d/%d", now,
                          serials_[update.order], absl::StrJoin(released_by_robot[order.robot], ","),
                          order.order_update_id, release_.released_nodes(update.order), order.nodes.size()));
      Publish(update.order, update.first_node);
    }
  }

  void Publish(int o, size_t first_node) {
    const vda5050::Order& order = release_.orders()[o];
    // The base each orderUpdateId leaves the vehicle with ends on this node.
    base_ends_[o].resize(order.order_update_id + 1);
    base_ends_[o][order.order_update_id] = static_cast<size_t>(release_.released_nodes(o) - 1);
    last_publish_[o] = std::chrono::steady_clock::now();
    vda5050::MessageHeader header;
    header.header_id = header_ids_[o]++;
    header.timestamp = api::Vda5050Timestamp();
    header.manufacturer = options_.manufacturer;
    header.serial_number = serials_[o];
    const std::string payload = vda5050::OrderJson(release_.orders()[o], header, first_node);
    const std::string topic = absl::StrCat(options_.interface_name, "/v2/", options_.manufacturer, "/", serials_[o],
                                           "/order");
    const int rc = mosquitto_publish(mosq_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                     payload.data(), 0, false);
    if (rc != MOSQ_ERR_SUCCESS) Fail(absl::StrCat("publish ", topic, ": ", mosquitto_strerror(rc)));
    ++orders_sent_;
  }

  double Now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() * options_.time_scale;
  }

  void Fail(const std::string& reason) {
    if (failure_.empty()) failure_ = reason;
    Log(absl::StrCat("FAILED: ", reason));
  }

  bool done() const { return started_ && release_.Done(); }
  bool failed() const { return !failure_.empty(); }
  bool started() const { return started_; }
  int online_count() const { return online_count_; }

  // The summary line (stdout) and, when done, the realised plan.
  int Finish(int exit_code, const std::string& why) {
    const double wall = started_ ? Now() / options_.time_scale : 0.0;
    const double cpu = started_ ? CpuSeconds() - cpu_at_start_ : 0.0;
    double realised_mission = 0.0;
    if (done()) {
      absl::StatusOr<Plan> realised = release_.Realised();
      if (!realised.ok()) {
        Log(std::string(realised.status().message()));
        exit_code = kExitFailure;
      } else {
        realised_mission = realised->mission_time_s;
        if (!options_.realised_out.empty()) {
          if (absl::Status status = WriteRealised(*realised); !status.ok()) {
            Log(std::string(status.message()));
            exit_code = kExitFailure;
          }
        }
      }
    }
    int updates = 0, max_updates = 0;
    for (size_t o = 0; o < release_.orders().size(); ++o) {
      updates += release_.updates(static_cast<int>(o));
      max_updates = std::max(max_updates, release_.updates(static_cast<int>(o)));
    }
    const size_t vehicles = release_.orders().size();
    std::cout << absl::StrFormat(
                     "{\"result\":%s,\"vehicles\":%d,\"tasks\":%d,\"tasks_ended\":%d,\"planned_mission_s\":%.6f,"
                     "\"realised_mission_s\":%.6f,\"realised_over_planned\":%.6f,\"order_updates\":%d,"
                     "\"order_updates_per_vehicle\":%.3f,\"order_updates_max\":%d,\"orders_sent\":%d,\"resends\":%d,"
                     "\"states_received\":%d,\"wall_s\":%.3f,\"cpu_s\":%.3f,\"cpu_share_of_one_core\":%.5f}",
                     vda5050::JsonQuote(why), vehicles, plan_.tasks.size(), release_.ended_tasks(),
                     plan_.mission_time_s, realised_mission,
                     plan_.mission_time_s > 0 ? realised_mission / plan_.mission_time_s : 0.0, updates,
                     vehicles > 0 ? static_cast<double>(updates) / vehicles : 0.0, max_updates, orders_sent_, resends_,
                     states_received_, wall, cpu, wall > 0 ? cpu / wall : 0.0)
              << std::endl;
    return exit_code;
  }

  const std::string& failure() const { return failure_; }

 private:
  absl::Status WriteRealised(const Plan& realised) {
    absl::StatusOr<RelayTree> tree = api::FromProto(response_.tree());
    if (!tree.ok()) return tree.status();
    const std::optional<Strategy> strategy = api::FromProto(response_.plan().strategy());
    if (!strategy.has_value()) return absl::InvalidArgumentError("--plan: plan.strategy is unknown");
    relayplan::v1::PlanDeploymentResponse out = response_;
    out.clear_vda5050_orders();
    *out.mutable_plan() = api::ToProto(realised, *tree, *strategy);
    absl::StatusOr<std::string> json = api::ToJson(out);
    if (!json.ok()) return json.status();
    std::ofstream file(options_.realised_out);
    file << *json << "\n";
    if (!file.good()) return absl::UnavailableError(absl::StrCat("--realised-out: cannot write ", options_.realised_out));
    return absl::OkStatus();
  }

  const Options& options_;
  relayplan::v1::PlanDeploymentResponse response_;
  Plan plan_;
  vda5050::FleetRelease release_;
  std::vector<std::string> serials_;
  std::map<std::string, int> order_of_serial_;
  std::vector<bool> online_;
  std::vector<int> header_ids_;
  std::vector<std::vector<size_t>> base_ends_;  // per order, by orderUpdateId
  std::vector<std::chrono::steady_clock::time_point> last_publish_;
  int online_count_ = 0;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_;
  double cpu_at_start_ = 0.0;
  mosquitto* mosq_ = nullptr;
  int orders_sent_ = 0;
  int resends_ = 0;
  int states_received_ = 0;
  std::string failure_;
};

void OnConnect(mosquitto* mosq, void* self, int rc) {
  auto* dispatcher = static_cast<Dispatcher*>(self);
  if (rc != 0) {
    dispatcher->Fail(absl::StrCat("the broker refused the connection: ", mosquitto_connack_string(rc)));
    return;
  }
  dispatcher->OnConnected(mosq);
}

void OnMessage(mosquitto*, void* self, const mosquitto_message* message) {
  static_cast<Dispatcher*>(self)->OnMessage(*message);
}

int Run(int argc, char** argv) {
  absl::StatusOr<Options> options = ParseOptions(argc, argv);
  if (!options.ok()) {
    std::cerr << "relayplan-dispatch: " << options.status().message() << "\n";
    return kExitBadInput;
  }
  bool read = false;
  const std::string text = ReadFile(options->plan_path, read);
  if (!read) {
    std::cerr << "relayplan-dispatch: --plan: cannot read " << options->plan_path << "\n";
    return kExitBadInput;
  }
  relayplan::v1::PlanDeploymentResponse response;
  if (absl::Status status = api::FromJson(text, response); !status.ok()) {
    std::cerr << "relayplan-dispatch: --plan: " << status.message() << "\n";
    return kExitBadInput;
  }
  absl::StatusOr<Plan> plan = api::FromProto(response.plan());
  if (!plan.ok()) {
    std::cerr << "relayplan-dispatch: --plan: " << plan.status().message() << "\n";
    return kExitBadInput;
  }
  relayplan::v1::Vda5050Options vda;
  vda.set_map_id(options->map_id);
  vda.set_service_action_type(options->service_action);
  absl::StatusOr<vda5050::OrderOptions> order_options =
      api::OrderOptionsFromProto(vda, response.plan().map_digest(), response.tree());
  if (!order_options.ok()) {
    std::cerr << "relayplan-dispatch: " << order_options.status().message() << "\n";
    return kExitBadInput;
  }
  absl::StatusOr<vda5050::FleetRelease> release = vda5050::FleetRelease::Create(*plan, *order_options);
  if (!release.ok()) {
    std::cerr << "relayplan-dispatch: --plan: " << release.status().message() << "\n";
    return kExitBadInput;
  }
  if (release->orders().empty()) {
    std::cerr << "relayplan-dispatch: --plan: no robot has a task\n";
    return kExitBadInput;
  }
  Dispatcher dispatcher(*options, response, *plan, *std::move(release));
  if (absl::Status status = dispatcher.CheckSerials(); !status.ok()) {
    std::cerr << "relayplan-dispatch: " << status.message() << "\n";
    return kExitBadInput;
  }

  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  mosquitto_lib_init();
  const std::string client_id = absl::StrCat("relayplan-dispatch-", getpid());
  mosquitto* mosq = mosquitto_new(client_id.c_str(), true, &dispatcher);
  if (mosq == nullptr) {
    std::cerr << "relayplan-dispatch: mosquitto_new failed\n";
    return kExitFailure;
  }
  mosquitto_connect_callback_set(mosq, OnConnect);
  mosquitto_message_callback_set(mosq, OnMessage);
  if (!options->username.empty()) {
    const char* password = std::getenv("RELAYPLAN_MQTT_PASSWORD");
    mosquitto_username_pw_set(mosq, options->username.c_str(), password);
  }
  if (!options->tls_ca.empty()) {
    const int rc = mosquitto_tls_set(mosq, options->tls_ca.c_str(), nullptr, nullptr, nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS) {
      std::cerr << "relayplan-dispatch: --tls-ca: " << mosquitto_strerror(rc) << "\n";
      return kExitBadInput;
    }
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options->timeout_s);
  int rc = mosquitto_connect(mosq, options->host.c_str(), options->port, 30);
  if (rc != MOSQ_ERR_SUCCESS) Log(absl::StrCat("connect: ", mosquitto_strerror(rc), "; retrying"));
  int exit_code = kExitOk;
  std::string why = "done";
  while (true) {
    if (dispatcher.done()) break;
    if (dispatcher.failed()) {
      exit_code = kExitFailure;
      why = dispatcher.failure();
      break;
    }
    if (g_stop.load()) {
      exit_code = kExitStopped;
      why = "stopped by a signal";
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      exit_code = kExitTimeout;
      why = dispatcher.started() ? "timeout" : absl::StrCat("timeout: ", dispatcher.online_count(), " vehicles online");
      break;
    }
    rc = mosquitto_loop(mosq, 100, 1);
    if (rc != MOSQ_ERR_SUCCESS && !g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      mosquitto_reconnect(mosq);
    }
  }
  Log(absl::StrCat("stopping: ", why));
  exit_code = dispatcher.Finish(exit_code, why);
  mosquitto_disconnect(mosq);
  mosquitto_loop(mosq, 100, 1);
  mosquitto_destroy(mosq);
  mosquitto_lib_cleanup();
  return exit_code;
}

}  // namespace
}  // namespace relayplan::dispatch

int main(int argc, char** argv) { return relayplan::dispatch::Run(argc, argv); }
