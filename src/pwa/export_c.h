#pragma once
#include <string>

#include "pwa/bst.h"
#include "pwa/pwa_law.h"

namespace plcbc {

/// Every knob of the C export, with its default.
struct CExportSettings {
  std::string prefix = "plcbc";    // C identifier prefix of every table, macro and function
  Locator locator = Locator::Bst;  // Bst: tree tables; Sequential: one leaf with all regions
  BstSettings bst;                 // the tree to write when locator == Bst
};

/// One self-contained C99 header: static const tables, dimension macros and
/// `static inline int <prefix>_eval(const double *x, double *u)` (writes u0, returns the region
/// index or -1 outside the domain); same answers as locate_sequential / region_u0. Throws
/// InputError for a prefix that is not a C identifier or a law with non-finite data.
std::string export_c(const PwaLaw& law, const CExportSettings& settings = {});

/// A C identifier: a letter or '_', then letters, digits or '_'.
bool is_c_identifier(const std::string& s);

/// Replaces each {{KEY}} in `text` by values.at(KEY); an unknown key is a std::logic_error.
std::string render_template(const std::string& text,
                            const std::vector<std::pair<std::string, std::string>>& values);

}  // namespace plcbc
