// SUMO over TraCI: the one Api implementation compiled against libtraci.
#include <libsumo/libtraci.h>

#include "api_impl.inc"

namespace uabs::traffic::sumo_detail {
std::unique_ptr<Api> makeTraciApi(const Connection& connection) { return std::make_unique<ApiImpl>(connection); }
}  // namespace uabs::traffic::sumo_detail
