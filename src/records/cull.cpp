// The cull stage's records, from its witness (the stage itself: pipeline/cull.cpp).
#include "records/records.h"

namespace pt {

void record_cull(const WorldOut& world, const CullWitness& witness, StageLog& log) {
  const Topology& t = world.topology;
  for (const CullFacing& f : witness.polygons) {
    if (f.culling_off) {
      log.add({{"polygon", f.id},
               {"object", t.object[f.id]},
               {"face", t.face(f.id)},
               {"verdict", "kept"},
               {"why", "culling is off for this object"}});
      continue;
    }
    ojson rec = {{"polygon", f.id},
                 {"object", t.object[f.id]},
                 {"face", t.face(f.id)},
                 {"eq", "E9"},
                 {"P0", arr(f.P0)},
                 {"Np", arr(f.Np)},
                 {"V", arr(f.V)},
                 {"Np_dot_V", f.Np_dot_V},
                 {"verdict", f.visible ? "visible" : "culled"}};
    if (f.orient < 0) rec["orientation"] = -1;
    log.add(rec);
  }
  log.set("eq", ojson::array({"E9"}));
}

}  // namespace pt
