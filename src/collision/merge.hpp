#pragma once
#include <vector>

#include "collision/raw_contact.hpp"
#include "model/state.hpp"

namespace millsim {

// One contact per touching pair (rule in docs/contact.md): the points of a
// body pair all merge; the points of a body and a mesh part merge when their
// normals are within the merge angle of the deepest one, so two triangles of
// one face (or adjacent facets of the shell) act once, while a ball wedged
// between a lifter face and the shell keeps two contacts.
// Merged: depth = max, point and normal = weighted means (weight: the depth, or
// for a hull's clipped face polygon, depth x the polygon's area share).
// Backends report the points of one pair next to each other (a Bullet manifold,
// one sphere's query of one part), so runs of equal (a, b) are merged without sorting.
// append: add to out's end instead of replacing it.
void merge_contacts(std::vector<RawContact>& raw, double merge_cos, std::vector<Contact>& out, bool append = false);

}  // namespace millsim
