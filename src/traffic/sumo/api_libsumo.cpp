// Embedded SUMO: the one Api implementation compiled against libsumo.
#include <libsumo/libsumo.h>

#include "api_impl.inc"

namespace uabs::traffic::sumo_detail {
std::unique_ptr<Api> makeEmbeddedApi(const Connection& connection) { return std::make_unique<ApiImpl>(connection); }
}  // namespace uabs::traffic::sumo_detail
