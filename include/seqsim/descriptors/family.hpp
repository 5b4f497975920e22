#pragma once
/// \file
/// A family of descriptors, the unit of extension: it names its descriptors, makes one by name,
/// declares its own command-line options and applies them to the run's descriptors of the
/// family before the run. State a family learns from the run itself (a dictionary from the first
/// frame) goes through RunContext::product; nothing family-specific lives in the command line.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

/// A command-line option of a family (`--NAME VALUE`, repeatable; values accumulate in order).
struct FamilyOption {
  std::string name;        ///< without the leading dashes, e.g. "template"
  std::string value_name;  ///< e.g. "FILES"
  std::string help;
  /// It sets descriptor parameters: applied before --param, so that NAME.x=... still sets one
  /// descriptor's own. Otherwise it is applied after --param, on the final parameters (a
  /// dictionary fitted before the run needs them).
  bool sets_parameters = false;
};

/// What configure() may need of the run beyond the option's values.
struct FamilySetup {
  int threads = 0;  ///< the run's --threads (0 = all cores), for preparation before the run
  std::string output_directory;  ///< the run's -o: files a family writes go under it
  /// Adds a function called for every frame whose descriptors all succeeded, while its context
  /// is alive (RunConfig::frame_hook; e.g. --per-vertex writes per-vertex values).
  std::function<void(std::function<void(const FrameContext&)>)> add_frame_hook;
};

class DescriptorFamily {
 public:
  virtual ~DescriptorFamily() = default;
  virtual std::string_view name() const = 0;
  /// Its descriptors, in the order they are listed and computed.
  virtual std::vector<std::string> descriptor_names() const = 0;
  /// A new descriptor with default parameters. \pre \p name is one of descriptor_names().
  virtual std::unique_ptr<Descriptor> make(const std::string& name) const = 0;
  /// The family's own command-line options.
  virtual std::vector<FamilyOption> options() const { return {}; }
  /// Applies the values given for \p option to \p selected, the run's descriptors of this family
  /// (possibly none). \return false when none of them uses the option (the command line says it
  /// is ignored). \throw OptionError, InputError.
  virtual bool configure(const FamilyOption& option, const std::vector<std::string>& values,
                         const std::vector<std::shared_ptr<Descriptor>>& selected, const FamilySetup& setup) const;
};

/// A family given as a list of names and factories, for families without options.
class ListedFamily : public DescriptorFamily {
 public:
  using Factory = std::function<std::unique_ptr<Descriptor>()>;
  ListedFamily(std::string name, std::vector<std::pair<std::string, Factory>> descriptors);
  std::string_view name() const override { return name_; }
  std::vector<std::string> descriptor_names() const override;
  std::unique_ptr<Descriptor> make(const std::string& name) const override;

 private:
  std::string name_;
  std::vector<std::pair<std::string, Factory>> descriptors_;
};

}  // namespace seqsim
